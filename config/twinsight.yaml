# twinsight daemon configuration, generated from the config schema (every key with its
# default): regenerate with  twinsight check-config --print-reference > config/twinsight.yaml
# Validate with  twinsightd --check-config FILE  or  twinsight check-config FILE...
# This file is the daemon's embedded default (the synthetic demo: sim:crossing with its
# three robots). Every key is optional; a key left out takes the same value as here.
# Unknown keys, wrong types and out-of-range values are rejected with the key path.
# SIGHUP re-reads the file: tunables apply from the next frame; keys and sections marked
# [restart] are reported as "needs restart" and keep their running value.

source:                       # [restart] the whole section
  # Where frames come from:
  #   v4l2:/dev/videoN   camera (mmap streaming)     file:PATH    video file (OpenCV/FFmpeg)
  #   folder:PATH        images sorted by name        gst:PIPELINE GStreamer, must end in appsink
  #   sim:SCENARIO       the synthetic world, rendered live (a name under config/scenarios/ or a path);
  #                      its robots broadcast their headings to source.sim.heading_port
  uri: "sim:crossing"
  width_px: 1280              # v4l2 frame width, pixels, [16, 8192]
  height_px: 720              # v4l2 frame height, pixels, [16, 8192]
  fps_hz: 30                  # v4l2 frame rate, frames per second, [1, 1000]
  pixel_format: yuyv          # v4l2 pixel format, yuyv | mjpeg
  buffer_count: 4             # v4l2 mmap buffers, count, [2, 32]
  controls:                   # v4l2 camera controls; auto modes stay off for stable colours
    exposure_auto: false      # true | false
    exposure_100us: -1        # manual exposure (-1 = leave as is), units of 100 us, [-1, 1000000]
    gain: -1                  # sensor gain (-1 = leave as is), driver units, [-1, 100000]
    white_balance_auto: false # true | false
    white_balance_temperature_k: -1 # white balance (-1 = leave as is), kelvin, [-1, 20000]
  read_timeout_ms: 2000       # v4l2: no frame for this long counts as a failure, ms, [10, 60000]
  playback_fps: 0             # file/folder pacing (0 = as fast as read), frames per second, [0, 1000]
  on_end: reopen              # when a finite source ends: reopen (loop) or stop (the daemon exits 0), reopen | stop
  reopen_initial_ms: 100      # first reopen delay after a failure; doubles per failure, ms, [1, 60000]
  reopen_max_ms: 5000         # reopen delay ceiling, >= reopen_initial_ms, ms, [1, 600000]
  sim:                        # sim: only
    heading_address: 127.0.0.1 # where the simulated robots send their NimbRo heading datagrams ("" = none)
    heading_port: 17001       # UDP port, [1, 65535]
    first_source_port: 17101  # robot i (from 0) sends from this port + i (0 = ephemeral), [0, 65000]
    paced: true               # true: real time; false: as fast as rendered
    seed: -1                  # world seed (-1 = the scenario's seed), [-1, 1073741824]
  fault:                      # fault injection (tests, soak): the source vanishes and comes back
    vanish_after_frames: 0    # good frames before read() fails as if unplugged (0 = off), frames, [0, 1000000000]
    vanish_for_ms: 2000       # then open() fails for this long; the capture thread reopens with backoff, ms, [0, 600000]
    repeat: false             # true: vanish again every vanish_after_frames frames after each return

logging:
  level: info                 # --log-level wins, trace | debug | info | warn | error | critical | off
  status_period_s: 5          # period of the one-line status log and systemd STATUS=, s, [0.05, 3600]
  latency_histogram_path: ""  # at exit: capture-to-output latency histogram as CSV (0.1 ms bins); "" = off

pipeline:
  queue_capacity_frames: 2    # [restart] frame queue length; newest frame wins, frames, [1, 64]
  consume: newest             # oldest (in order) or newest (skip to the newest queued frame), oldest | newest
  watchdog_stall_s: 5         # one frame taking longer withholds the systemd WATCHDOG=1, s, [0.1, 600]

detector:                     # HOG-feature AdaBoost cascade (docs/detector.md)
  model_path: ""              # [restart] cascade model file; "" = the shipped data/models/detector.yml
  min_window_h_px: 104        # smallest scanned window height, pixels, [8, 10000]
  max_window_h_px: 720        # largest scanned window height, >= min_window_h_px, pixels, [8, 10000]
  scale_factor: 1.2           # ratio between scanned window heights, [1.01, 4]
  stride_px: 2                # window step of the fine scan, base-window pixels, [1, 64]
  coarse_stride_px: 8         # coarse scan step for the first refine_stages stages (0 = off), pixels, [0, 64]
  refine_stages: 5            # stages run on the coarse grid before refining around hits, [1, 1000]
  roi_v_min_px: 0             # rows above are not scanned, pixels, [0, 100000]
  roi_px: []                  # [x, y, w, h] rectangle to scan; [] = the whole image, pixels, [0, 100000]
  nms_iou: 0.4                # windows grouped / boxes suppressed above this IoU, [0, 1]
  min_neighbors: 2            # raw windows needed for a detection, [1, 1000]
  min_score: 0                # detections with a lower score are dropped, [-1e+09, 1e+09]
  upscale_octave: 2x          # 2x: windows under 0.8 x the model's window (51.2 px) scanned on the image at 2x; unused while min_window_h_px >= 51.2, none | 2x

size_gate:                    # size plausibility from the camera pose (detect/size_gate.hpp, docs/detector.md)
  enabled: true               # drop boxes too short or too tall for where they stand
  min_height_m: 0.6           # an upright robot's box reaches at least this high (the igus robot: 0.88 m), m, [0, 10]
  max_height_m: 1.2           # ... and at most this, > min_height_m, m, [0, 10]
  border_px: 2                # boxes this close to the image's top or bottom edge are not judged, px, [0, 1000]

heading:                      # [restart] heading SVM (docs/heading_foot_geometry.md)
  enabled: true               # false: no heading estimation (identification by position only)
  model_path: data/models/heading # prefix of PREFIX.svm + PREFIX.yaml
  filter:                     # per-tracklet temporal heading filter (heading/filter.hpp; docs/heading_foot_geometry.md)
    enabled: true             # report the filtered heading per detection (raw kept in raw_headings()); false: raw per-frame heading
    bins: 72                  # absolute-heading bins, [12, 360]
    turn_rate_std_rad_s: 2    # heading change std per second of dt, rad/s, [0, 50]
    reset_rate_per_s: 0.5     # uniform mixed in per second, 1/s, [0, 10]
    likelihood_floor: 0.1     # outlier floor of the per-frame likelihood, [0, 1]
    class_kernel_std_rad: 0.45 # von Mises kernel width per class, rad, [0.05, 2]
    half_window_rad: 0.8      # mode neighbourhood of the estimate, rad, [0.01, 3.14159]
    max_dt_s: 1               # longer gaps restart the filter, s, [0.01, 60]
    raw_gate_rad: 0.3         # report the raw heading when within this of the filtered one (0 = always filtered), rad, [0, 3.14159]

foot:                         # field-green segmentation and foot scan
  hue_min: 30                 # static field green, OpenCV hue, [0, 179]
  hue_max: 90                 # >= hue_min, OpenCV hue, [0, 179]
  sat_min: 50                 # saturation floor, [0, 255]
  val_min: 25                 # value floor (low, shadows stay green), [0, 255]
  val_max: 255                # >= val_min, [0, 255]
  auto_green: true            # estimate the field green from each frame
  auto_hue_halfwidth: 14      # green = estimated hue +- this, OpenCV hue, [1, 60]
  auto_update_rate: 0.05      # weight of each new frame in the estimate, [0, 1]
  auto_sat_fraction: 0.55     # green's saturation floor, fraction of the field's median S, [0, 1]
  auto_region_fraction: 0.5   # lower part of the image that is sampled, [0.05, 1]
  min_field_fraction: 0.2     # sampled pixels that must be green to trust the estimate, [0, 1]
  morph_kernel_px: 3          # erode-then-dilate kernel (0 = none), px, [0, 31]
  roi_margin_x_fraction: 0.15 # the ROI extends this far each side, of box width, [0, 2]
  roi_up_fraction: 0.4        # the ROI starts this far above the box bottom, of box height, [0, 1]
  roi_down_fraction: 0.3      # ... and ends this far below it, of box height, [0, 2]
  min_roi_green_fraction: 0.15 # less green around a box: unreliable, fall back to the box bottom, [0, 1]
  line_margin_fraction: 0.6   # a row whose side margins are this non-green is a field line, [0, 1]
  min_row_fraction: 0.2       # robot pixels the foot row needs, of box width, [0, 1]
  knee_gap_fraction: 0.06     # parts this far below the legs still count (knee gap), of box height, [0, 0.5]
  knee_part_min_height_fraction: 0.12 # ... if this tall (a shin, not a field line), of box height, [0, 1]
  knee_link_below: true       # ... and straight under the kept legs (false: bounding boxes overlapping)
  u_from_lowest_row: true     # foot u = mean column of the lowest robot row reached
  mark_tail_fraction: 0.03    # non-green going on this far below the sole = a field mark, of box height, [0, 0.5]
  follow_overhang_fraction: 0.05 # a run below the sole reaching this far past it = a field line (< 0 = off), of box width, [-1, 1]
  border_run_is_line: true    # a run of the foot rows reaching the ROI's side border = a field line
  nearer_margin_fraction: 0.1 # another box hides this robot's pixels if its bottom is this much lower, of box height, [0, 1]
  max_rise_fraction: 0.2      # a foot row this far above the box bottom is no foot: box bottom, of box height, [0, 1]
  exg_lowest_row: true        # lowest row and u by excess green (2G-R-B) around the mask's row: shadowed grass is not sole, a blurred last sole row is
  exg_sole_fraction: 0.65     # ... a sole pixel is this far from the grass level (just below) to the sole level, [0, 1]
  exg_rows_up: 2              # ... rows above the mask's row looked at, rows, [0, 20]
  exg_rows_down: 1            # ... rows below it, rows, [0, 20]
  exg_grass_below_rows: 3     # ... grass level of a row from the 2 rows this far below, rows, [1, 20]
  exg_line_margin: 10         # ... brighter (max of B,G,R) than that grass by this: a field line (the soles are dark), [0, 255]
  sole_lowest_row: false      # foot = lowest rows of sole pixels (grey and darker than the ROI's grass) in the box's columns, tried before the mask scan
  sole_chroma_fraction: 0.5   # ... sole chroma (2G-R-B)/(B+G+R+1) below this fraction of the grass's, [0, 1]
  sole_dark_fraction: 0.6     # ... sole max(B,G,R) below this fraction of the grass's, [0, 2]
  sole_min_row_fraction: 0.03 # ... sole pixels a row needs, of box width, [0, 1]
  sole_thick_fraction: 0.02   # ... rows the soles are tall at least, of box height, [0, 0.5]

team:                         # team colour marker on the upper arms (team/marker.hpp, docs/identification.md "Team marker")
  enabled: true               # false: no marker reading; every tracklet may carry a teammate's label
  band_top_fraction: 0.15     # shoulder band starts this far down the box, of box height, [0, 1]
  band_bottom_fraction: 0.45  # ... and ends here, > band_top_fraction, of box height, [0, 1]
  band_side_fraction: 0       # box width left out each side, of box width, [0, 0.45]
  min_saturation: 0.6         # HSV saturation of a marker pixel, [0, 1]
  min_value: 0.2              # HSV value of a marker pixel, [0, 1]
  field_hue_halfwidth_deg: 40 # hues this near the estimated field green are grass, deg, [0, 180]
  own_marker_hue_deg: -1      # our own marker's hue (-1: we wear none), deg, [-1, 360]
  own_hue_halfwidth_deg: 25   # hues this near our own marker are ours, deg, [0, 180]
  min_marker_fraction: 0.05   # band share of marker pixels that makes a view "marked", [0, 1]
  min_band_px: 60             # smaller bands are not judged, px, [1, 1000000]
  min_views: 5                # judged views before a tracklet's verdict, views, [1, 100000]
  window_views: 30            # the evidence's memory (running mean, then exponential), views, [1, 100000]
  opponent_share: 0.6         # marked share that makes the tracklet an opponent (never a teammate's label), [0, 1]
  own_share: 0.25             # marked share at most for "own", < opponent_share, [0, 1]

camera:                       # the observer's camera (here: the sim scenario's camera)
  calibration_file: data/camera/sim_1280x720.yaml # [restart] OpenCV FileStorage calibration
  height_m: 1                 # optical centre above the ground, m, [0, 100]
  pitch_rad: 0.314159         # > 0 looks down, rad, [-3.14159, 3.14159]
  roll_rad: 0                 # rad, [-3.14159, 3.14159]
  yaw_rad: 0                  # > 0 looks left of the observer's x axis, rad, [-3.14159, 3.14159]
  observer_heading_rad: 0     # fixed camera: its absolute heading psi_obs, rad, [-3.14159, 3.14159]
  foot_to_centre_m: 0.115     # lowest visible pixel -> robot centre along the ray, m, [0, 1]
  foot_to_centre_cos_m: 0.04  # ... minus this x cos(relative heading) when the heading is known, m, [-0.5, 0.5]
  ground_column: box_centre   # bearing of the ground point from the foot (lowest row) or the box centre (body axis), foot | box_centre

tracker:                      # Kalman + Hungarian tracklets (docs/tracking.md)
  cost: centre                # centre (the paper) or centre_iou, centre | centre_iou
  max_distance_px: 80         # D_max (or max_distance_image_heights [0, 100], in image heights; not both), pixels, [0, 100000]
  max_distance_height_ratio: 0 # D_max grows with the box: max(max_distance_px, this x box height) (0 = off), [0, 100]
  min_iou: 0                  # centre_iou only: pairs below are rejected, [0, 1]
  min_hits_frames: 3          # lazy initialisation near an existing tracklet, frames, [1, 1000]
  min_hits_far_frames: 1      # initialisation elsewhere (1 = greedy), frames, [1, 1000]
  lazy_init_radius_px: 100    # "near" for lazy initialisation (or lazy_init_radius_image_heights [0, 100], in image heights; not both), pixels, [0, 100000]
  max_misses_frames: 10       # lazy deletion (or max_lost_s [0, 3600], s: deleted when last associated longer ago than this; not both), frames, [0, 100000]
  buffer_length_frames: 30    # T_pos / T_rot length, frames, [1, 100000]
  min_detection_score: -1e+09 # detections below are ignored, [-1e+09, 1e+09]
  size_smoothing: 0.6         # box size EMA weight of the newest detection, [0.001, 1]
  max_dt_s: 1                 # prediction step clamp (stalls, clock jumps), s, [1e-06, 3600]
  jerk_psd_px2_s5: 20000      # process noise (white jerk PSD) (or jerk_psd_image_heights2_s5 [0, 1e+06], in image heights; not both), px^2/s^5, [0, 1e+12]
  measurement_noise_px: 4     # box centre noise (or measurement_noise_image_heights [1e-06, 10], in image heights; not both), pixels, [0.001, 10000]
  initial_velocity_std_px_s: 150 # initial velocity std (or initial_velocity_std_image_heights_s [0, 1000], in image heights; not both), px/s, [0, 1e+06]
  initial_acceleration_std_px_s2: 300 # initial acceleration std (or initial_acceleration_std_image_heights_s2 [0, 10000], in image heights; not both), px/s^2, [0, 1e+07]
  # Lengths in image heights (a fraction of the image height) fit any image size;
  # config/track_mot.yaml uses them.

identifier:                   # heading matching (docs/identification.md)
  mode: improved              # paper (G exactly as published) or improved, paper | improved
  tau_frames: 5               # tau: heading pairs needed, frames, [1, 1000]
  buffer_length_frames: 10    # slots of T_rot / R_rot compared, <= the tracker's, frames, [1, 1000]
  image_diagonal_px: 1468.6   # C_max (1280x720), px, [1, 100000]
  include_tentative: false    # also label tentative tracklets
  robot_ids: [1, 2, 3]        # [restart] the team (ids as in heading_receiver.robots)
  label_memory_s: 10          # a robot unseen this long is lost, s, [0, 3600]
  max_prediction_s: 1         # prediction of unseen robots uses velocity for at most this long, s, [0, 60]
  position_time_constant_s: 0.2 # low-pass of ground positions, s, [0, 100]
  velocity_time_constant_s: 0.5 # low-pass of the velocity from filtered positions, s, [0, 100]
  filter_reset_distance_m: 1.5 # a measurement this far from the prediction resets the filter, m, [0, 1000]
  # improved mode, tuned for the network of the identification bar (docs/identification.md)
  use_heading_confidence: true # weight each slot by its heading confidence
  bound_bonus: 0.05           # subtracted from G for a robot's current tracklet (hysteresis), [0, 1]
  hold_cost: 1                # G of a robot and its current tracklet without heading evidence, [0, 1.4]
  rebind_max_distance_m: 1    # without heading evidence, a tracklet this close to a remembered robot takes its label, m, [0, 100]
  stream_lag_ms: 300          # a live stream not covering the frame yet counts with its heading this much earlier, ms, [0, 10000]
  evidence_time_constant_s: 3 # long-term heading evidence per tracklet and robot (0 = off), s, [0, 3600]
  evidence_delay_ms: 250      # buffer slots this old are final for the long-term evidence, ms, [0, 10000]
  heading_error_cap_rad: 1.6  # per-pair error cap of the long-term evidence, rad, [0, 3.14159]
  bind_confirm_frames: 3      # a new binding must win this many frames in a row, frames, [1, 1000]
  ambiguity_margin: 0         # a new heading binding must beat every rival (robot or tracklet) by this much G (0 = off; 0.05 measured: docs/identification.md), [0, 10]
  min_heading_weight: 0       # heading term weight at least this once a pair has long-term evidence (0 = gamma), [0, 1]
  stale_heading_gate_rad: 1   # stale stream: refuse hold/rebind when seen headings differ this much from the last broadcast, rad, [0, 3.14159]
  max_mean_heading_error_rad: 0.6 # heading gate: a pair whose mean seen-vs-broadcast heading error exceeds this is not labelled, rad, [0, 3.14159]
  max_robot_speed_mps: 0.6    # reachability gate: a remembered robot is no tracklet farther than it could have walked since last seen (0 = off), m/s, [0, 20]
  reach_margin_m: 0.5         # the reachability gate's constant slack, m, [0, 100]
  reach_margin_fraction: 0.15 # the reachability gate's slack per metre of the tracklet's range, [0, 10]
  encounter_overlap: 0.3      # overlapping tracklets withhold labels until headings confirm them (0 = off), share of the smaller box, [0, 1]

heading_store:                # received headings per robot (docs/nimbro.md)
  history_samples: 300        # kept per robot, samples, [2, 100000]
  stale_after_ms: 500         # no sample for this long: stream stale, ms, [1, 3.6e+06]
  max_gap_ms: 250             # interpolate only between samples this close, ms, [1, 60000]
  max_extrapolation_ms: 100   # beyond the newest sample by at most this, ms, [0, 60000]
  extrapolation: hold         # beyond the newest sample: its heading (hold) or its rate too (linear), hold | linear
  offset_window_ms: 10000     # sliding window of the clock offset estimate, ms, [1, 3.6e+06]
  assumed_min_latency_ms: 0   # L_min subtracted from the offset estimate, ms, [0, 10000]
  clock_jump_ms: 1000         # a delay this far from the estimate is a sender clock jump, ms, [1, 3.6e+06]
  clock_jump_samples: 3       # consecutive late samples before the estimate restarts, samples, [1, 1000]

heading_receiver:             # [restart] NimbRo topic transport v1 input (UDP)
  bind_address: 0.0.0.0       # local address
  port: 17001                 # UDP port (the robots' launch files use 17001), [0, 65535]
  inbox_capacity: 4096        # held between two drains; newer ones dropped, headings, [1, 1048576]
  receive_buffer_bytes: 0     # SO_RCVBUF (0 = system default), bytes, [0, 268435456]
  log_interval_ms: 5000       # rate limit of warnings, per kind, ms, [0, 3.6e+06]
  rate_window_ms: 2000        # window of the per-robot heading rate in the status line, ms, [100, 600000]
  reassembly:                 # NimbRo fragment reassembly
    max_pending_messages: 32  # messages being reassembled at once, messages, [1, 4096]
    max_message_bytes: 1048576 # payload limit, compressed and uncompressed, bytes, [48, 67108864]
    counter_stale_window: 16  # backward counter steps dropped as stale, [0, 32767]
    counter_reset_gap_ms: 2000 # silence after which any counter is accepted, ms, [0, 3.6e+06]
    completed_memory_ms: 1000 # late fragments of completed messages are dropped as duplicates this long, ms, [0, 60000]
  robots:                     # only these senders are accepted; none: no receiver
    - {id: 1, address: 127.0.0.1, port: 17101}
    - {id: 2, address: 127.0.0.1, port: 17102}
    - {id: 3, address: 127.0.0.1, port: 17103}

observer:                     # [restart] the observer's own state (docs/observer_state.md)
  mode: static                # static (fixed camera: the camera section) or state (walking robot: received per frame), static | state
  own_robot_id: -1            # its RobotHeading stream in heading_receiver.robots is its heading too (-1 = none), [-1, 1000000]
  bind_address: 127.0.0.1     # local address of the observer-state socket (mode state)
  port: 17002                 # UDP port: JointState / RobotHeading over NimbRo, or the TWOS datagram, [0, 65535]
  senders:                    # only these senders are accepted (port 0: any port)
    - {address: 127.0.0.1, port: 0}
  pan_joint: neck_yaw         # JointState name of the head pan joint
  tilt_joint: head_pitch      # JointState name of the head tilt joint
  log_interval_ms: 5000       # rate limit of warnings, per kind, ms, [0, 3.6e+06]
  store:                      # same tolerance as heading_store (keys and ranges as there)
    history_samples: 300      # kept per robot, samples, [2, 100000]
    stale_after_ms: 500       # no sample for this long: stream stale, ms, [1, 3.6e+06]
    max_gap_ms: 250           # interpolate only between samples this close, ms, [1, 60000]
    max_extrapolation_ms: 100 # beyond the newest sample by at most this, ms, [0, 60000]
    extrapolation: hold       # beyond the newest sample: its heading (hold) or its rate too (linear), hold | linear
    offset_window_ms: 10000   # sliding window of the clock offset estimate, ms, [1, 3.6e+06]
    assumed_min_latency_ms: 0 # L_min subtracted from the offset estimate, ms, [0, 10000]
    clock_jump_ms: 1000       # a delay this far from the estimate is a sender clock jump, ms, [1, 3.6e+06]
    clock_jump_samples: 3     # consecutive late samples before the estimate restarts, samples, [1, 1000]
  reassembly:                 # NimbRo fragment reassembly
    max_pending_messages: 32  # messages being reassembled at once, messages, [1, 4096]
    max_message_bytes: 1048576 # payload limit, compressed and uncompressed, bytes, [48, 67108864]
    counter_stale_window: 16  # backward counter steps dropped as stale, [0, 32767]
    counter_reset_gap_ms: 2000 # silence after which any counter is accepted, ms, [0, 3.6e+06]
    completed_memory_ms: 1000 # late fragments of completed messages are dropped as duplicates this long, ms, [0, 60000]

kinematics:                   # camera chain trunk -> neck_yaw -> head_pitch -> camera (igus Humanoid Open Platform URDF)
  neck_xyz_m: [-0.0284999999999998, 0, 0.1365] # neck_yaw origin in trunk_link, m, each [-2, 2]
  neck_rpy_rad: [0, 0, -0.145633370434016] # ... its roll, pitch, yaw, rad, each [-6.28319, 6.28319]
  head_xyz_m: [0, 0, 0.0504999999999999] # head_pitch origin in neck_link, m, each [-2, 2]
  head_rpy_rad: [0, 0, 0.145633370434016] # ..., rad, each [-6.28319, 6.28319]
  camera_xyz_m: [0.0735836299363487, -0.0320999963345818, 0.070595781755363] # camera_joint origin in head_link, m, each [-2, 2]
  camera_rpy_rad: [-1.60399263964928, 0, -1.57079632679489] # ... (optical frame: z forward, x right, y down), rad, each [-6.28319, 6.28319]
  trunk_height_m: 0.562       # trunk_link origin above the ground, standing (sole at -0.562 in the URDF), m, [0.05, 3]
  trunk_pitch_rad: 0          # nominal posture when the trunk angles are not received (flagged), > 0 leans forward, rad, [-1.5708, 1.5708]
  trunk_roll_rad: 0           # ... > 0 leans right, rad, [-1.5708, 1.5708]

pose_output:                  # [restart] fused poses, UDP multicast (docs/pose_packet.md)
  enabled: false              # true needs key_file (mode 0600; refused if group/others can read it)
  group: 239.255.43.21        # IPv4 multicast group
  port: 17010                 # UDP port, [1, 65535]
  ttl: 1                      # multicast TTL, hops, [0, 255]
  interface_address: 127.0.0.1 # outgoing interface address (the robot's Wi-Fi address on a robot)
  loopback: true              # also deliver to listeners on this machine
  key_file: /etc/twinsight/team.key # team HMAC key, hex or raw, >= 16 bytes
  team_id: 1                  # [0, 65535]
  observer_id: 1              # [0, 65535]
  fault_fail_every_n_sends: 0 # fault injection: every Nth datagram goes to port 0 and fails in the socket (counted; 0 = off), [0, 1000000]

live_view:                    # [restart] annotated MJPEG view over HTTP (docs/live_view.md)
  enabled: false              # off by default; true serves http://bind_address:port/
  bind_address: 127.0.0.1     # IPv4/IPv6 literal; 127.0.0.1 = this machine only (0.0.0.0: every interface)
  port: 8765                  # TCP port (0 = any free port, logged), [0, 65535]
  max_fps: 10                 # frames taken from the pipeline at most, per s, [0.01, 60]
  jpeg_quality: 75            # JPEG quality, [1, 100]
  max_width_px: 1280          # wider frames are downscaled before annotation, px, [64, 8192]
  max_clients: 4              # open connections at most (more get 503), [1, 64]
  client_timeout_s: 10        # a request or a write stuck this long drops the client, s, [0.1, 3600]
  frame_wait_s: 5             # GET /frame.jpg waits this long for a frame (then 503), s, [0.1, 600]
  thread_nice: 10             # added to the view thread's nice value (annotate + encode + serve), [0, 19]
  map_range_m: 8              # forward extent of the inset top-down map, m, [1, 100]
  map_size_px: 240            # side of the inset map (0 = no map), px, [0, 2000]
  access_token: ""            # every request must carry it (?token= or Authorization: Bearer), 16-128 of A-Za-z0-9._~-; empty: none on a loopback bind_address, generated at start (logged) on any other

recording:                    # [restart] record frames + heading datagrams (docs/recording.md)
  enabled: false              # true: each start records into dir/rec-YYYYMMDD-HHMMSS (UTC)
  dir: /var/lib/twinsight/recordings # parent folder (created)
  max_size_mb: 2048           # stop recording (state full) before the folder exceeds this, MiB, [1, 1e+07]
  every_nth_frame: 1          # record every n-th processed frame, [1, 10000]
  queue_capacity_frames: 8    # waiting for the writer thread; newer ones dropped, frames, [1, 1024]
  queue_capacity_datagrams: 4096 # waiting for the writer; newer ones dropped, datagrams, [1, 1000000]
  png_compression: 1          # PNG level, 0 (fast) .. 9 (small); always lossless, [0, 9]
