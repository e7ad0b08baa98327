# twinsight daemon configuration (default). Validate with:
#   twinsightd --check-config FILE      or      twinsight check-config FILE...
# Every key is optional (values shown are the built-in defaults, except
# source.uri, whose built-in default is v4l2:/dev/video0); unknown keys,
# wrong types and out-of-range values are rejected with the key path.
# SIGHUP re-reads the file: tunables apply from the next frame; keys marked
# [restart] are reported as "needs restart" and keep their running value.

source:                       # [restart] the whole section
  # Where frames come from:
  #   v4l2:/dev/videoN   camera (mmap streaming)     file:PATH    video file (OpenCV/FFmpeg)
  #   folder:PATH        images sorted by name        gst:PIPELINE GStreamer, must end in appsink
  #   sim:SCENARIO       the synthetic world (not available yet)
  uri: "gst:videotestsrc is-live=true ! video/x-raw,width=1280,height=720,framerate=30/1 ! videoconvert ! appsink max-buffers=2 drop=true"
  width_px: 1280              # v4l2 frame width, pixels, [16, 8192]
  height_px: 720              # v4l2 frame height, pixels, [16, 8192]
  fps_hz: 30                  # v4l2 frame rate, frames per second, [1, 1000]
  pixel_format: yuyv          # v4l2 pixel format: yuyv | mjpeg
  buffer_count: 4             # v4l2 mmap buffers, count, [2, 32]
  controls:                   # v4l2 camera controls; auto modes stay off for stable colours
    exposure_auto: false      # true | false
    exposure_100us: -1        # manual exposure, units of 100 us, [-1, 1000000]; -1 = leave as is
    gain: -1                  # sensor gain, driver units, [-1, 100000]; -1 = leave as is
    white_balance_auto: false # true | false
    white_balance_temperature_k: -1  # kelvin, [-1, 20000]; -1 = leave as is
  read_timeout_ms: 2000       # v4l2: no frame for this long counts as a failure, ms, [10, 60000]
  playback_fps: 0             # file/folder pacing, frames per second, [0, 1000]; 0 = as fast as read
  on_end: reopen              # when a finite source ends: reopen (loop) | stop (the daemon exits 0)
  reopen_initial_ms: 100      # first reopen delay after a failure, ms, [1, 60000]; doubles per failure
  reopen_max_ms: 5000         # reopen delay ceiling, ms, [1, 600000], >= reopen_initial_ms

logging:
  level: info                 # trace | debug | info | warn | error | critical | off (--log-level wins)
  status_period_s: 5          # period of the one-line status log and systemd STATUS=, s, [0.05, 3600]

pipeline:
  queue_capacity_frames: 2    # [restart] frame queue length, frames, [1, 64]; newest frame wins
  consume: newest             # newest (skip to the newest queued frame) | oldest (in order)
  watchdog_stall_s: 5         # one frame taking longer withholds the systemd WATCHDOG=1, s, [0.1, 600]
