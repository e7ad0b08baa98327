# Six robots in random play in front of the camera.
name: dense
use: eval
duration_s: 30
fps: 30
seed: 606
camera: {x_m: -4.4, y_m: 0.0, heading_deg: 0, height_m: 1.15, pitch_deg: 22}
lighting: {intensity: 1.0, intensity_variation: 0.06, color_temperature_k: 5200, sun_patches: 1}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.7, motion_blur_prob: 0.03}
scene: {people: 6, tables: 2, ball_x_m: -0.8, ball_y_m: 0.0}
network: {latency_ms: 18, jitter_ms: 10, loss_prob: 0.04, burst_enter_prob: 0.02, outage_rate_per_min: 0.5}
robots:
  - {id: 1, x_m: -2.5, y_m: 1.0, heading_deg: 0, area_m: [-3.2, 0.5, -2.0, 2.0], script: [{action: random, duration_s: 60}]}
  - {id: 2, x_m: -2.0, y_m: -1.0, heading_deg: 90, area_m: [-3.2, 0.5, -2.0, 2.0], script: [{action: random, duration_s: 60}]}
  - {id: 3, x_m: -1.0, y_m: 0.5, heading_deg: 180, area_m: [-3.2, 0.5, -2.0, 2.0], script: [{action: random, duration_s: 60}]}
  - {id: 4, x_m: -0.5, y_m: -0.8, heading_deg: -90, area_m: [-3.2, 0.5, -2.0, 2.0], script: [{action: random, duration_s: 60}]}
  - {id: 5, x_m: 0.3, y_m: 1.2, heading_deg: 45, area_m: [-3.2, 0.5, -2.0, 2.0], script: [{action: random, duration_s: 60}]}
  - {id: 6, x_m: -1.6, y_m: 0.0, heading_deg: -135, area_m: [-3.2, 0.5, -2.0, 2.0], script: [{action: random, duration_s: 60}]}
