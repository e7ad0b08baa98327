# Long occlusions: the referee walks in and stands 6 s in front of robot 1;
# robot 3 stays 5+ s hidden behind robot 2 (both on the camera's line of sight).
name: occlusion_long
use: eval
duration_s: 24
fps: 30
seed: 202
camera: {x_m: -4.3, y_m: 0.2, heading_deg: 0, height_m: 1.1, pitch_deg: 20}
lighting: {intensity: 0.95, intensity_variation: 0.08, variation_period_s: 12, color_temperature_k: 4200}
effects: {noise_sigma: 3.5, blur_sigma_px: 0.7}
scene:
  people: 6
  tables: 2
  ball_x_m: -0.5
  ball_y_m: -1.2
  referee: {enabled: true, path_m: [-0.8, 4.2, -2.9, 0.55, -2.9, 0.55, -0.5, -4.5], start_s: 1.0, speed_mps: 1.1, pause_s: 6.5}
network: {latency_ms: 15, jitter_ms: 8, loss_prob: 0.03, outage_rate_per_min: 1.0, outage_min_s: 2, outage_max_s: 5}
robots:
  - id: 1
    x_m: -1.8
    y_m: 0.9
    heading_deg: 180
    script:
      - {action: stand, duration_s: 3}
      - {action: turn, heading_deg: 90}
      - {action: stand, duration_s: 4}
      - {action: turn, heading_deg: -45}
      - {action: stand, duration_s: 20}
  - id: 2
    x_m: -2.3
    y_m: -0.4
    heading_deg: 0
    script:
      - {action: stand, duration_s: 2}
      - {action: side_step, distance_m: 0.3, speed_mps: 0.1}
      - {action: stand, duration_s: 8}
      - {action: side_step, distance_m: -0.6, speed_mps: 0.1}
      - {action: stand, duration_s: 20}
  - id: 3
    x_m: -0.3
    y_m: -1.0
    heading_deg: 150
    script:
      - {action: walk_to, x_m: -0.6, y_m: -0.4, speed_mps: 0.15}
      - {action: turn, heading_deg: -90}
      - {action: stand, duration_s: 6}
      - {action: turn, heading_deg: 180}
      - {action: walk_to, x_m: -1.4, y_m: 1.5, speed_mps: 0.18}
