# A live GStreamer test pattern at VGA, 30 fps: runs without a camera.
source:
  uri: "gst:videotestsrc is-live=true pattern=ball ! video/x-raw,width=640,height=480,framerate=30/1 ! videoconvert ! appsink max-buffers=2 drop=true"
logging:
  status_period_s: 2
