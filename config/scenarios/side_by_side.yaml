# Two robots walk side by side with the same heading (heading cannot tell
# them apart), then split up; a third crosses them.
name: side_by_side
use: eval
duration_s: 24
fps: 30
seed: 404
camera: {x_m: -4.2, y_m: -0.3, heading_deg: 5, height_m: 1.0, pitch_deg: 18}
lighting: {intensity: 1.0, intensity_variation: 0.05, color_temperature_k: 5000, flicker_amplitude: 0.03}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.7}
scene: {people: 5, tables: 2, ball_x_m: 1.0, ball_y_m: -1.0}
network: {latency_ms: 12, jitter_ms: 6, loss_prob: 0.02}
robots:
  - id: 1
    x_m: 0.5
    y_m: 0.35
    heading_deg: 180
    script:
      - {action: walk_to, x_m: -2.3, y_m: 0.35, speed_mps: 0.2}
      - {action: turn, heading_deg: 90}
      - {action: walk_to, x_m: -2.3, y_m: 1.5, speed_mps: 0.2}
      - {action: turn, heading_deg: 0}
      - {action: walk_to, x_m: -0.5, y_m: 1.5, speed_mps: 0.2}
  - id: 2
    x_m: 0.5
    y_m: -0.35
    heading_deg: 180
    script:
      - {action: walk_to, x_m: -2.3, y_m: -0.35, speed_mps: 0.2}
      - {action: turn, heading_deg: 90}
      - {action: walk_to, x_m: -2.3, y_m: 0.8, speed_mps: 0.2}
      - {action: turn, heading_deg: 0}
      - {action: walk_to, x_m: -0.5, y_m: 0.8, speed_mps: 0.2}
  - id: 3
    x_m: -1.5
    y_m: -2.5
    heading_deg: 90
    script:
      - {action: stand, duration_s: 6}
      - {action: walk_to, x_m: -1.2, y_m: 2.5, speed_mps: 0.22}
      - {action: random, duration_s: 30}
