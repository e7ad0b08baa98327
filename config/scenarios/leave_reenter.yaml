# Robots walk out of the camera's view (sideways and far) and come back.
name: leave_reenter
use: eval
duration_s: 30
fps: 30
seed: 303
camera: {x_m: -4.0, y_m: 0.0, heading_deg: 0, height_m: 0.9, pitch_deg: 15}
lighting: {intensity: 1.05, color_temperature_k: 5600, sun_patches: 2, sun_strength: 0.5, sun_variation_period_s: 9}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.6, motion_blur_prob: 0.05}
scene: {people: 4, tables: 3, ball_x_m: 0.2, ball_y_m: 0.4}
network: {latency_ms: 10, jitter_ms: 5, loss_prob: 0.02, burst_enter_prob: 0.02}
robots:
  - id: 1
    x_m: -2.0
    y_m: 0.5
    heading_deg: 90
    script:
      - {action: walk_to, x_m: -2.0, y_m: 3.4, speed_mps: 0.25}
      - {action: stand, duration_s: 3}
      - {action: turn, heading_deg: -90}
      - {action: walk_to, x_m: -1.8, y_m: -0.5, speed_mps: 0.25}
      - {action: random, duration_s: 30}
  - id: 2
    x_m: -1.2
    y_m: -0.8
    heading_deg: -90
    script:
      - {action: walk_to, x_m: -1.8, y_m: -3.4, speed_mps: 0.22}
      - {action: turn, heading_deg: 90}
      - {action: stand, duration_s: 4}
      - {action: walk_to, x_m: -1.0, y_m: 0.2, speed_mps: 0.22}
      - {action: random, duration_s: 30}
  - id: 3
    x_m: -3.2
    y_m: 0.0
    heading_deg: 180
    script:
      - {action: walk_to, x_m: -4.6, y_m: -1.2, speed_mps: 0.25}
      - {action: stand, duration_s: 5}
      - {action: walk_to, x_m: -2.5, y_m: 0.3, speed_mps: 0.25}
      - {action: random, duration_s: 30}
