# Training: random behaviour of 3 robots, varied camera, lighting and effects.
name: train_random_1
use: train
duration_s: 60
fps: 30
seed: 701
camera: {x_m: -4.0, y_m: 0.5, heading_deg: -5, height_m: 0.85, pitch_deg: 14}
lighting: {intensity: 1.15, intensity_variation: 0.12, variation_period_s: 10, color_temperature_k: 6500, color_temperature_variation_k: 800, sun_patches: 3, sun_strength: 0.6}
effects: {noise_sigma: 2.5, blur_sigma_px: 0.6, motion_blur_prob: 0.08, jpeg_quality: 90}
scene:
  grass_hue_shift: 0.2
  people: 5
  tables: 1
  ball_x_m: -0.5
  ball_y_m: 0.5
network: {latency_ms: 12, jitter_ms: 5, loss_prob: 0.03, burst_enter_prob: 0.01, outage_rate_per_min: 0.5}
robots:
  - {id: 1, x_m: -2.3, y_m: -0.4, heading_deg: -110, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 2, x_m: -1.6, y_m: 0.8, heading_deg: -40, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 3, x_m: -0.9, y_m: -1.2, heading_deg: 30, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
