// The simulated observer camera: pinhole intrinsics with OpenCV's rational
// distortion model (k1, k2, p1, p2, k3, k4, k5, k6), mounted on an observer
// standing in the field frame. Immutable after construction; thread-compatible.
// Frames: field/world (x, y on the ground, z up, metres); observer (x forward,
// y left, z up); camera (OpenCV: x right, y down, z along the optical axis).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

namespace twinsight::sim {

struct CameraIntrinsics {
  int width_px = 1280;
  int height_px = 720;
  double fx_px = 680.0, fy_px = 680.0, cx_px = 640.0, cy_px = 360.0;
  /// OpenCV order: k1, k2, p1, p2, k3, k4, k5, k6.
  std::array<double, 8> distortion{0.012, -0.002, 0.0004, -0.0003, 0.0, 0.09, 0.004, 0.0};
};

struct ObserverPose {
  double x_m = 0.0, y_m = 0.0;  ///< Observer position, field frame.
  double heading_rad = 0.0;     ///< Observer yaw, field frame.
  double cam_height_m = 1.0;    ///< Optical centre above the ground.
  double cam_pitch_rad = 0.3;   ///< Positive = looking down.
  double cam_roll_rad = 0.0;    ///< Positive = clockwise as seen from behind the camera.
};

class SimCamera {
 public:
  SimCamera(const CameraIntrinsics& intrinsics, const ObserverPose& pose);

  /// Projects a world point; false when it is behind the near plane or outside
  /// the range where the distortion model is monotonic (then u, v are unset).
  bool project(const Eigen::Vector3f& world, float& u_px, float& v_px, float& depth_m) const;
  /// Same, for a point already in camera coordinates.
  bool project_camera(const Eigen::Vector3f& cam, float& u_px, float& v_px) const;

  /// Unit ray in world coordinates through the (distorted) pixel (u, v).
  [[nodiscard]] Eigen::Vector3d pixel_ray_world(double u_px, double v_px) const;
  /// Distorted pixel -> undistorted normalised coordinates (iterative inverse).
  [[nodiscard]] Eigen::Vector2d undistort(double u_px, double v_px) const;

  /// World -> observer frame (x forward, y left, z up).
  [[nodiscard]] Eigen::Vector3d world_to_observer(const Eigen::Vector3d& w) const;

  [[nodiscard]] const CameraIntrinsics& intrinsics() const { return k_; }
  [[nodiscard]] const ObserverPose& pose() const { return pose_; }
  [[nodiscard]] const Eigen::Isometry3f& camera_from_world() const { return cam_from_world_; }
  [[nodiscard]] const Eigen::Vector3d& position_world() const { return position_; }

  /// Writes camera.yaml (cv::FileStorage: camera_matrix, distortion_coefficients
  /// 1x8, image_width, image_height). Throws std::runtime_error naming the file.
  void write_yaml(const std::string& path) const;

  /// Returns a copy scaled to another image size (intrinsics scale, distortion kept).
  [[nodiscard]] SimCamera scaled(int width_px, int height_px) const;

 private:
  CameraIntrinsics k_;
  ObserverPose pose_;
  Eigen::Isometry3f cam_from_world_;
  Eigen::Isometry3d world_from_observer_;
  Eigen::Vector3d position_;
  float r2_max_ = 4.0F;  ///< Largest undistorted r^2 where the model is monotonic.
};

}  // namespace twinsight::sim
