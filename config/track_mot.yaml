# Tracklet layer tuned for MOTChallenge pedestrians (TUD: 640x480, 25 fps, ACF
# public detections). Tuned by grid search on the sum of MOTA over BOTH TUD
# sequences (TUD-Campus and TUD-Stadtmitte; no held-out sequence), see
# docs/tracking.md for the grid, the figures and the paper-mode comparison.
tracker:
  cost: centre_iou              # paper: centre
  min_iou: 0.1
  max_distance_px: 45           # D_max
  min_hits_frames: 2            # lazy initialisation near existing tracklets
  min_hits_far_frames: 1        # greedy elsewhere (the paper)
  lazy_init_radius_px: 100
  max_misses_frames: 15         # lazy deletion
  buffer_length_frames: 30
  size_smoothing: 0.45
  measurement_noise_px: 5
  jerk_psd_px2_s5: 300
mot:
  fps: 25
  image_width_px: 640
  image_height_px: 480
  report: confirmed_detected
  box: filtered
  backfill_tentative: false
