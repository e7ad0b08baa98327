# Training: random behaviour of 4 robots, varied camera, lighting and effects.
name: train_random_2
use: train
duration_s: 60
fps: 30
seed: 702
camera: {x_m: -4.5, y_m: -0.6, heading_deg: 8, height_m: 1.2, pitch_deg: 26}
lighting: {intensity: 0.8, intensity_variation: 0.15, variation_period_s: 6, color_temperature_k: 3300, color_temperature_variation_k: 500, flicker_amplitude: 0.06, flicker_hz: 3.1}
effects: {noise_sigma: 5.0, blur_sigma_px: 0.9, motion_blur_prob: 0.05, jpeg_quality: 75}
scene:
  grass_hue_shift: -0.3
  people: 7
  tables: 2
  ball_x_m: 0.0
  ball_y_m: 0.5
network: {latency_ms: 16, jitter_ms: 7, loss_prob: 0.03, burst_enter_prob: 0.01, outage_rate_per_min: 0.5}
robots:
  - {id: 1, x_m: -2.3, y_m: -0.4, heading_deg: -110, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 2, x_m: -1.6, y_m: 0.8, heading_deg: -40, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 3, x_m: -0.9, y_m: -1.2, heading_deg: 30, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
  - {id: 4, x_m: -0.2, y_m: 1.6, heading_deg: 100, area_m: [-3.3, 1.0, -2.4, 2.4], script: [{action: random, duration_s: 120}]}
