# Tracklet layer tuned for MOTChallenge pedestrians (TUD: 640x480, 25 fps, ACF
# public detections). Tuned by grid search on the sum of MOTA over BOTH TUD
# sequences (TUD-Campus and TUD-Stadtmitte; no held-out sequence), see
# docs/tracking.md for the grid, the figures and the paper-mode comparison.
# Lengths are in image heights and the deletion time in seconds, so the config
# carries over to other image sizes and frame rates (`twinsight track` reads
# both from seqinfo.ini); each value is the tuned pixel / frame value at
# 480 px and 25 fps.
tracker:
  cost: centre_iou              # paper: centre
  min_iou: 0.1
  max_distance_image_heights: 0.09375          # D_max, 45 px at 480 px
  min_hits_frames: 2            # lazy initialisation near existing tracklets, detections
  min_hits_far_frames: 1        # greedy elsewhere (the paper)
  lazy_init_radius_image_heights: 0.2083333333 # 100 px at 480 px
  max_lost_s: 0.62              # lazy deletion: 15 missed frames at 25 fps kept, the 16th deletes
  buffer_length_frames: 30
  size_smoothing: 0.45
  measurement_noise_image_heights: 0.0104166667  # 5 px at 480 px
  jerk_psd_image_heights2_s5: 0.00130208333      # 300 px^2/s^5 at 480 px
  initial_velocity_std_image_heights_s: 0.3125   # 150 px/s (the built-in default) at 480 px
  initial_acceleration_std_image_heights_s2: 0.625  # 300 px/s^2 (the built-in default) at 480 px
mot:
  fps: 25
  image_width_px: 640
  image_height_px: 480
  report: confirmed_detected
  box: filtered
  backfill_tentative: false
