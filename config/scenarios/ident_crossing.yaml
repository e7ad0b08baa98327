# Identification under the issue-6 bar's network (docs/identification.md): three robots
# cross each other's paths; robot 3 stands 6 s hidden behind the referee; every robot's
# broadcast goes through 150 +- 50 ms latency, 20 % random loss (plus bursts), sender clock
# offsets of up to +-800 ms and one 3 s outage of all robots during the crossing of 1 and 2.
# Held-out figures: seed 31; tune on seeds 41/42 (twinsight sim --seed).
name: ident_crossing
use: eval
duration_s: 22
fps: 30
seed: 303
camera: {x_m: -4.2, y_m: 0.0, heading_deg: 0, height_m: 1.0, pitch_deg: 18}
lighting: {intensity: 1.0, intensity_variation: 0.05, color_temperature_k: 4800, sun_patches: 1}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.7}
scene:
  people: 5
  tables: 2
  ball_x_m: -0.6
  ball_y_m: 1.0
  referee: {enabled: true, path_m: [-2.5, 4.0, -2.7, 0.05, -2.9, -4.5], start_s: 5.0, speed_mps: 1.1, pause_s: 7.0}
network:
  latency_ms: 150
  jitter_ms: 50
  jitter_distribution: uniform
  loss_prob: 0.2
  clock_offset_max_ms: 800
  outages:
    - {start_s: 6.0, duration_s: 3.0}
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
      - {action: walk_to, x_m: -1.2, y_m: 0.1, speed_mps: 0.2}
      - {action: stand, duration_s: 6}
      - {action: turn, heading_deg: 0}
      - {action: walk_to, x_m: 0.5, y_m: -0.3, speed_mps: 0.2}
