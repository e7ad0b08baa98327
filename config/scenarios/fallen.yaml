# Robots fall (front and back) and get up; one kicks the ball.
name: fallen
use: eval
duration_s: 24
fps: 30
seed: 505
camera: {x_m: -4.2, y_m: 0.0, heading_deg: 0, height_m: 1.0, pitch_deg: 20}
lighting: {intensity: 0.9, intensity_variation: 0.1, variation_period_s: 8, color_temperature_k: 3800}
effects: {noise_sigma: 4.0, blur_sigma_px: 0.8, jpeg_quality: 85}
scene: {people: 5, tables: 2, ball_x_m: -1.3, ball_y_m: -0.4}
network: {latency_ms: 14, jitter_ms: 7, loss_prob: 0.03, outage_rate_per_min: 0.5}
robots:
  - id: 1
    x_m: -2.0
    y_m: 0.8
    heading_deg: -120
    script:
      - {action: walk_to, x_m: -2.1, y_m: 0.1, speed_mps: 0.2}
      - {action: fall, direction: front, lie_s: 4}
      - {action: stand, duration_s: 1}
      - {action: walk_to, x_m: -1.5, y_m: 1.2, speed_mps: 0.2}
      - {action: fall, direction: back, lie_s: 3}
      - {action: random, duration_s: 30}
  - id: 2
    x_m: -1.0
    y_m: -1.2
    heading_deg: 90
    script:
      - {action: stand, duration_s: 5}
      - {action: fall, direction: back, lie_s: 5}
      - {action: walk_to, x_m: -1.25, y_m: -0.6, speed_mps: 0.15}
      - {action: turn, heading_deg: -90}
      - {action: kick}
      - {action: random, duration_s: 30}
