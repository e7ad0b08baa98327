# Training scenario for the heading SVM (docs/heading_foot_geometry.md,
# "Shipped model"): six robots on random walks, warm dim light, low camera
# turned right, shifted grass hue, motion blur and JPEG.
name: heading_train_e
use: train
duration_s: 40
fps: 30
seed: 811
camera: {x_m: -4.4, y_m: 0.8, heading_deg: -10, height_m: 0.7, pitch_deg: 13}
lighting: {intensity: 0.75, intensity_variation: 0.15, variation_period_s: 7, color_temperature_k: 3200, color_temperature_variation_k: 600, sun_patches: 1, sun_strength: 0.4}
effects: {noise_sigma: 4.0, blur_sigma_px: 0.9, motion_blur_prob: 0.1, jpeg_quality: 80}
scene: {people: 6, tables: 3, grass_hue_shift: -0.2, ball_x_m: -1.2, ball_y_m: -0.6}
robots:
  - {id: 1, x_m: -2.6, y_m: -1.0, heading_deg: 20, area_m: [-3.6, 0.8, -2.2, 2.2], script: [{action: random, duration_s: 40}]}
  - {id: 2, x_m: -1.8, y_m: 1.1, heading_deg: 95, area_m: [-3.6, 0.8, -2.2, 2.2], script: [{action: random, duration_s: 40}]}
  - {id: 3, x_m: -1.0, y_m: -0.2, heading_deg: 170, area_m: [-3.6, 0.8, -2.2, 2.2], script: [{action: random, duration_s: 40}]}
  - {id: 4, x_m: -0.3, y_m: 1.6, heading_deg: 245, area_m: [-3.6, 0.8, -2.2, 2.2], script: [{action: random, duration_s: 40}]}
  - {id: 5, x_m: 0.4, y_m: -1.4, heading_deg: 320, area_m: [-3.6, 0.8, -2.2, 2.2], script: [{action: random, duration_s: 40}]}
  - {id: 6, x_m: -2.9, y_m: 0.6, heading_deg: 200, area_m: [-3.6, 0.8, -2.2, 2.2], script: [{action: random, duration_s: 40}]}
