# A USB camera (e.g. Logitech C905 as in the paper) at 720p, manual exposure
# and white balance so that the field-green segmentation sees stable colours.
source:
  uri: v4l2:/dev/video0
  width_px: 1280
  height_px: 720
  fps_hz: 30
  pixel_format: mjpeg          # 720p at 30 fps needs MJPEG on USB 2.0 webcams
  controls:
    exposure_auto: false
    exposure_100us: 150        # 15 ms
    gain: 64
    white_balance_auto: false
    white_balance_temperature_k: 4500
  read_timeout_ms: 1000
logging:
  level: info
  status_period_s: 10
