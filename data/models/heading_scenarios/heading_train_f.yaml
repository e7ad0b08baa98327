# Training scenario for the heading SVM (docs/heading_foot_geometry.md,
# "Shipped model"): five robots on random walks, bright cold light with sun
# patches and flicker, high camera turned left, rolled.
name: heading_train_f
use: train
duration_s: 40
fps: 30
seed: 812
camera: {x_m: -4.6, y_m: -0.7, heading_deg: 9, height_m: 1.25, pitch_deg: 25, roll_deg: -2}
lighting: {intensity: 1.25, intensity_variation: 0.1, variation_period_s: 11, color_temperature_k: 7000, color_temperature_variation_k: 900, sun_patches: 3, sun_strength: 0.7, flicker_amplitude: 0.04, flicker_hz: 2.3}
effects: {noise_sigma: 2.0, blur_sigma_px: 0.5, motion_blur_prob: 0.05, jpeg_quality: 92}
scene: {people: 3, tables: 1, grass_hue_shift: 0.3}
robots:
  - {id: 1, x_m: -2.4, y_m: 0.3, heading_deg: 300, area_m: [-3.8, 0.6, -2.4, 2.4], script: [{action: random, duration_s: 40}]}
  - {id: 2, x_m: -1.5, y_m: -1.5, heading_deg: 60, area_m: [-3.8, 0.6, -2.4, 2.4], script: [{action: random, duration_s: 40}]}
  - {id: 3, x_m: -0.7, y_m: 1.2, heading_deg: 140, area_m: [-3.8, 0.6, -2.4, 2.4], script: [{action: random, duration_s: 40}]}
  - {id: 4, x_m: 0.2, y_m: -0.5, heading_deg: 215, area_m: [-3.8, 0.6, -2.4, 2.4], script: [{action: random, duration_s: 40}]}
  - {id: 5, x_m: -3.1, y_m: -0.9, heading_deg: 10, area_m: [-3.8, 0.6, -2.4, 2.4], script: [{action: random, duration_s: 40}]}
