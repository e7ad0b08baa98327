# Training: random behaviour of 5 robots, varied camera, lighting and effects.
name: train_random_3
use: train
duration_s: 60
fps: 30
seed: 703
camera: {x_m: -4.1, y_m: 0.0, heading_deg: 0, height_m: 1.0, pitch_deg: 18, roll_deg: 2}
lighting: {intensity: 1.0, intensity_variation: 0.1, variation_period_s: 15, color_temperature_k: 5000, color_temperature_variation_k: 1200, sun_patches: 2}
effects: {noise_sigma: 3.5, blur_sigma_px: 0.7, motion_blur_prob: 0.1}
scene:
  grass_hue_shift: 0.0
  people: 9
  tables: 3
  ball_x_m: 0.5
  ball_y_m: 0.5
  referee: {enabled: true, path_m: [-1.0, -4.2, -2.0, 0.0, 0.5, 4.2], start_s: 8, speed_mps: 0.9, pause_s: 4}
network: {latency_ms: 20, jitter_ms: 9, loss_prob: 0.03, burst_enter_prob: 0.01, outage_rate_per_min: 0.5}
robots:
  - {id: 1, x_m: -2.3, y_m: -0.4, heading_deg: -110, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 2, x_m: -1.6, y_m: 0.8, heading_deg: -40, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 3, x_m: -0.9, y_m: -1.2, heading_deg: 30, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 4, x_m: -0.2, y_m: 1.6, heading_deg: 100, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 5, x_m: 0.5, y_m: -2.0, heading_deg: 170, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
