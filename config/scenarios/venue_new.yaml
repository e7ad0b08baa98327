# A venue the shipped models never saw (docs/recording.md):
# bluish carpet, cold dim hall light with flicker, a high camera looking
# down from the side; three robots on random walks. Recorded with one seed to
# label and retrain, evaluated with another.
name: venue_new
use: eval
duration_s: 30
fps: 30
seed: 7001
camera: {x_m: -4.6, y_m: -0.6, heading_deg: 8, height_m: 1.25, pitch_deg: 22}
lighting: {intensity: 0.7, intensity_variation: 0.1, color_temperature_k: 7800, flicker_amplitude: 0.05, sun_patches: 0, light_azimuth_deg: -60}
effects: {noise_sigma: 4.0, blur_sigma_px: 0.8, motion_blur_prob: 0.05}
scene: {people: 7, tables: 2, grass_hue_shift: 0.45, ball_x_m: -1.5, ball_y_m: 0.9}
network: {latency_ms: 15, jitter_ms: 6, loss_prob: 0.03}
robots:
  - {id: 1, x_m: -2.8, y_m: 0.9, heading_deg: 30, area_m: [-3.6, 0.4, -1.8, 1.8], script: [{action: random, duration_s: 30}]}
  - {id: 2, x_m: -1.6, y_m: -1.0, heading_deg: 150, area_m: [-3.6, 0.4, -1.8, 1.8], script: [{action: random, duration_s: 30}]}
  - {id: 3, x_m: -0.6, y_m: 0.4, heading_deg: 260, area_m: [-3.6, 0.4, -1.8, 1.8], script: [{action: random, duration_s: 30}]}
