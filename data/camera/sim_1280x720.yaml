%YAML:1.0
---
# Default calibration for twinsight's simulated 1280x720 camera (the sim's
# CameraIntrinsics defaults: about 87 deg horizontal field of view, OpenCV
# rational model k1 k2 p1 p2 k3 k4 k5 k6).
# Same keys as OpenCV's calibration tools write; `twinsight sim` writes its
# own camera.yaml per sequence with these keys, which takes precedence there.
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 680.0, 0., 640.0, 0., 680.0, 360.0, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 8
   dt: d
   data: [ 0.012, -0.002, 0.0004, -0.0003, 0.0, 0.09, 0.004, 0.0 ]
