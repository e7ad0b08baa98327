# Runs once over a folder of images (sorted by name), then exits 0.
source:
  uri: folder:/var/lib/twinsight/frames
  playback_fps: 10
  on_end: stop
pipeline:
  consume: oldest
logging:
  level: debug
  status_period_s: 1
