# Identification under the issue-6 bar's network (docs/identification.md): the referee
# stands 6 s in front of robot 1, robot 3 stays 5+ s hidden behind robot 2 and then walks
# across robot 1's line of sight; broadcasts go through 150 +- 50 ms latency, 20 % random
# loss (plus bursts), sender clock offsets of up to +-800 ms and one 3 s outage of all robots.
# Held-out figures: seed 31; tune on seeds 41/42 (twinsight sim --seed).
name: ident_occlusion
use: eval
duration_s: 20
fps: 30
seed: 404
camera: {x_m: -4.3, y_m: 0.2, heading_deg: 0, height_m: 1.1, pitch_deg: 20}
lighting: {intensity: 0.95, intensity_variation: 0.08, variation_period_s: 12, color_temperature_k: 4200}
effects: {noise_sigma: 3.5, blur_sigma_px: 0.7}
scene:
  people: 6
  tables: 2
  ball_x_m: -0.5
  ball_y_m: -1.2
  referee: {enabled: true, path_m: [-0.8, 4.2, -2.9, 0.55, -2.9, 0.55, -0.5, -4.5], start_s: 1.0, speed_mps: 1.1, pause_s: 6.5}
network:
  latency_ms: 150
  jitter_ms: 50
  jitter_distribution: uniform
  loss_prob: 0.2
  clock_offset_max_ms: 800
  outages:
    - {start_s: 12.0, duration_s: 3.0}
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
      - {action: walk_to, x_m: -1.0, y_m: 1.8, speed_mps: 0.18}
