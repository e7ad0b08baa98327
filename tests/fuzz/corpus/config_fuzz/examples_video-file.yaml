# Replays a recorded video at its recording rate, looping at the end.
source:
  uri: file:/var/lib/twinsight/recording.avi
  playback_fps: 30
  on_end: reopen
pipeline:
  consume: oldest              # process every frame in order (offline-like replay)
  queue_capacity_frames: 8
