# A moving observer: it walks 1.6 m sideways and back (gait sway and bob), its
# head pans +-15 deg and tilts +-2 deg, while a kicked ball rolls across the
# field and three robots walk in front. Eval only (never used in training).
name: observer_walk
use: eval
duration_s: 10
fps: 30
seed: 303
camera: {x_m: -4.4, y_m: -0.8, heading_deg: 0, height_m: 1.0, pitch_deg: 18}
camera_motion:
  pan_amplitude_deg: 15
  pan_period_s: 9
  tilt_amplitude_deg: 2
  tilt_period_s: 5
  walk_speed_mps: 0.25
  walk_heading_deg: 90
  walk_distance_m: 1.6
  sway_amplitude_m: 0.02
  bob_amplitude_m: 0.01
  step_period_s: 0.55
lighting: {intensity: 1.0, intensity_variation: 0.05, color_temperature_k: 5000, sun_patches: 1}
effects: {noise_sigma: 3.0, blur_sigma_px: 0.7, motion_blur_prob: 0.1, motion_blur_px: 5}
scene:
  people: 4
  tables: 2
  ball_x_m: -2.6
  ball_y_m: -1.4
  ball_vx_mps: 0.5
  ball_vy_mps: 0.9
  ball_friction_mps2: 0.3
  ball_kicks: [5.0, 0.4, -1.0, 9.0, -0.7, 0.3]
network: {latency_ms: 12, jitter_ms: 6, loss_prob: 0.03}
robots:
  - id: 1
    x_m: -2.2
    y_m: 1.4
    heading_deg: -90
    script:
      - {action: walk_to, x_m: -1.8, y_m: -1.4, speed_mps: 0.22}
      - {action: turn, heading_deg: 90}
      - {action: walk_to, x_m: -2.0, y_m: 0.8, speed_mps: 0.22}
  - id: 2
    x_m: -1.2
    y_m: -1.2
    heading_deg: 120
    script:
      - {action: walk_to, x_m: -2.4, y_m: 1.0, speed_mps: 0.2}
      - {action: kick}
      - {action: walk_to, x_m: -1.4, y_m: -0.6, speed_mps: 0.2}
  - id: 3
    x_m: 0.3
    y_m: 0.4
    heading_deg: 180
    script:
      - {action: walk_to, x_m: -1.0, y_m: 0.0, speed_mps: 0.2}
      - {action: turn, heading_deg: 45}
      - {action: walk_to, x_m: 0.2, y_m: 1.0, speed_mps: 0.2}
