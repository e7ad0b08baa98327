# Detector training scenario (not for evaluation), lower camera, warmer light:
# Four robots random-walk 1..6 m in front of the camera, falling now and then.
name: detector_walk_b
use: train
duration_s: 40
fps: 30
seed: 502
camera: {x_m: -4.3, y_m: 0.8, heading_deg: -10, height_m: 0.85, pitch_deg: 10}
lighting: {intensity: 1.0, intensity_variation: 0.1, color_temperature_k: 4200, sun_patches: 0, flicker_amplitude: 0.05}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.7, motion_blur_prob: 0.05}
scene: {people: 3, tables: 1, grass_hue_shift: 0.15, ball_x_m: -2.0, ball_y_m: -0.5}
robots:
  - id: 1
    x_m: -3.0
    y_m: 1.0
    heading_deg: 0
    area_m: [-3.5, 1.5, -2.0, 2.0]
    loop: true
    script:
      - {action: random, duration_s: 12}
      - {action: fall, direction: front, lie_s: 2}
      - {action: random, duration_s: 10}
  - id: 2
    x_m: -1.0
    y_m: -1.0
    heading_deg: 90
    area_m: [-3.5, 1.5, -2.0, 2.0]
    loop: true
    script:
      - {action: random, duration_s: 18}
      - {action: fall, direction: back, lie_s: 2}
  - id: 3
    x_m: 0.5
    y_m: 1.2
    heading_deg: 180
    area_m: [-3.5, 1.5, -2.0, 2.0]
    loop: true
    script:
      - {action: random, duration_s: 25}
  - id: 4
    x_m: -2.0
    y_m: -1.8
    heading_deg: 45
    area_m: [-3.5, 1.5, -2.0, 2.0]
    loop: true
    script:
      - {action: random, duration_s: 8}
      - {action: kick}
      - {action: random, duration_s: 8}
