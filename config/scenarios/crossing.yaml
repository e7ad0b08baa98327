# Three robots cross each other's paths in front of the camera.
name: crossing
use: eval
duration_s: 20
fps: 30
seed: 101
camera: {x_m: -4.2, y_m: 0.0, heading_deg: 0, height_m: 1.0, pitch_deg: 18}
lighting: {intensity: 1.0, intensity_variation: 0.05, color_temperature_k: 4800, sun_patches: 1}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.7}
scene: {people: 5, tables: 2, ball_x_m: -1.0, ball_y_m: 0.8}
network: {latency_ms: 12, jitter_ms: 6, loss_prob: 0.03}
robots:
  - id: 1
    x_m: -2.0
    y_m: 1.6
    heading_deg: -90
    script:
      - {action: walk_to, x_m: -1.6, y_m: -1.6, speed_mps: 0.22}
      - {action: turn, heading_deg: 90}
      - {action: walk_to, x_m: -2.2, y_m: 1.4, speed_mps: 0.22}
  - id: 2
    x_m: -1.6
    y_m: -1.6
    heading_deg: 90
    script:
      - {action: walk_to, x_m: -2.1, y_m: 1.6, speed_mps: 0.2}
      - {action: turn, heading_deg: -90}
      - {action: walk_to, x_m: -1.5, y_m: -1.4, speed_mps: 0.2}
  - id: 3
    x_m: 0.5
    y_m: 0.0
    heading_deg: 180
    script:
      - {action: walk_to, x_m: -2.6, y_m: 0.2, speed_mps: 0.2}
      - {action: turn, heading_deg: 0}
      - {action: walk_to, x_m: 0.5, y_m: -0.3, speed_mps: 0.2}
