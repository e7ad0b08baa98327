# Training scenario for the heading SVM (docs/heading_foot_geometry.md):
# five robots on random walks in front of the camera.
name: heading_train_a
use: train
duration_s: 60
fps: 30
seed: 201
camera: {x_m: -4.2, y_m: 0.0, heading_deg: 0, height_m: 1.0, pitch_deg: 18}
lighting: {intensity: 1.0, intensity_variation: 0.15, color_temperature_k: 4800, sun_patches: 2}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.7}
scene: {people: 4, tables: 2, grass_hue_shift: 0.0}
robots:
  - id: 1
    x_m: -2.3
    y_m: -1.2
    heading_deg: 73
    area_m: [-3.6, 0.6, -2.0, 2.0]
    script:
      - {action: random, duration_s: 60}
  - id: 2
    x_m: -1.6
    y_m: 0.9
    heading_deg: 146
    area_m: [-3.6, 0.6, -2.0, 2.0]
    script:
      - {action: random, duration_s: 60}
  - id: 3
    x_m: -0.9
    y_m: -0.3
    heading_deg: 219
    area_m: [-3.6, 0.6, -2.0, 2.0]
    script:
      - {action: random, duration_s: 60}
  - id: 4
    x_m: -0.2
    y_m: 1.5
    heading_deg: 292
    area_m: [-3.6, 0.6, -2.0, 2.0]
    script:
      - {action: random, duration_s: 60}
  - id: 5
    x_m: 0.5
    y_m: 0.2
    heading_deg: 5
    area_m: [-3.6, 0.6, -2.0, 2.0]
    script:
      - {action: random, duration_s: 60}
