// Camera model: OpenCV calibration (pinhole + rational distortion), camera pose
// above the ground plane, pixel <-> ground point in the observer frame, bearing.
//
// Frames (docs/heading_foot_geometry.md):
//   observer: x forward, y left, z up; origin on the ground below the camera.
//   camera optical frame: z forward (optical axis), x right, y down.
// With a zero pose the optical axis looks along observer +x. The camera-to-
// observer rotation is R = Rz(yaw) * Ry(pitch) * Rx(roll) * R0, where R0 maps
// optical axes to observer axes; positive pitch tilts the camera DOWN towards
// the ground, positive roll turns the camera about its optical axis clockwise
// as seen from behind the camera (observer y towards z; same convention as the
// sim's ObserverPose), positive yaw turns it to the left.
//
// Units: metres, radians, pixels. Angles in config and code are radians only.
// Pure; CameraModel is immutable after construction apart from set_pose(),
// so concurrent const use is safe (thread-compatible).
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/observation.hpp"

namespace twinsight::geometry {

/// Bad or missing calibration file; the message names the file and the key.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Intrinsics as OpenCV's calibration tools write them. Plain data.
struct CameraCalibration {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  ///< [fx 0 cx; 0 fy cy; 0 0 1], pixels.
  cv::Mat distortion = cv::Mat::zeros(1, 8, CV_64F);  ///< 1xN CV_64F, N in {4,5,8,12,14}.
  int image_width_px = 0;
  int image_height_px = 0;

  /// Reads a cv::FileStorage YAML/XML file. Keys: camera_matrix (or cameraMatrix)
  /// 3x3, distortion_coefficients (or distCoeffs) 1xN / Nx1 with N in
  /// {4,5,8,12,14}, image_width, image_height. Throws CalibrationError naming
  /// the file and key on a missing, mis-sized or invalid entry.
  static CameraCalibration load(const std::string& path);
  /// Writes the keys camera_matrix, distortion_coefficients, image_width, image_height.
  void save(const std::string& path) const;
};

/// Which image column locate() takes the robot's bearing from.
enum class GroundColumn : std::uint8_t {
  kFoot,       ///< obs.foot_px.x: the mean column of the lowest robot row (one foot).
  kBoxCentre,  ///< The detector box's centre column: the body's axis, where the robot's
               ///< centre is (a walking robot's lowest row is one foot, off to one side).
};

/// Pose of the camera above the ground in the observer frame. Plain data.
struct CameraPose {
  double height_m = 0.6;   ///< Optical centre above the ground plane z = 0.
  double pitch_rad = 0.3;  ///< > 0: looking down.
  double roll_rad = 0.0;
  double yaw_rad = 0.0;    ///< > 0: looking left of observer +x.
};

/// Pixel <-> ground geometry for one camera. Thread-compatible.
class CameraModel {
 public:
  CameraModel(CameraCalibration calibration, const CameraPose& pose);

  /// Changes the pose (e.g. from the robot's kinematics, once per frame).
  void set_pose(const CameraPose& pose);
  [[nodiscard]] const CameraPose& pose() const { return pose_; }
  [[nodiscard]] const CameraCalibration& calibration() const { return calib_; }

  /// Ray direction (unit vector, observer frame) through a (distorted) pixel.
  [[nodiscard]] cv::Vec3d pixel_ray(cv::Point2f px) const;
  /// Ground point (x forward, y left, metres) seen at `px`; nullopt when the
  /// ray does not hit z = 0 in front of the camera (at or above the horizon).
  [[nodiscard]] std::optional<cv::Point2d> pixel_to_ground(cv::Point2f px) const;
  /// Pixel (with distortion) of a 3D point in the observer frame; nullopt when
  /// the point is behind the camera. The pixel may lie outside the image.
  [[nodiscard]] std::optional<cv::Point2f> point_to_pixel(const cv::Vec3d& p_m) const;
  /// Pixel of the ground point (x, y, 0).
  [[nodiscard]] std::optional<cv::Point2f> ground_to_pixel(cv::Point2d xy_m) const;
  /// Bearing atan2(y, x) of the ray through `px` (defined above the horizon too).
  [[nodiscard]] double bearing(cv::Point2f px) const;
  /// Image row v of the horizon at column u (where rays turn horizontal);
  /// nullopt when the horizon does not cross that column within a wide band
  /// around the image (e.g. camera looking steeply down).
  [[nodiscard]] std::optional<double> horizon_v_px(double u_px) const;

  /// Height above the ground (m) of the ray through `top_px` where it passes over the
  /// ground point seen at `bottom_px` (same horizontal distance from the camera): how
  /// tall an upright object is that stands at bottom_px and reaches up to top_px.
  /// nullopt when bottom_px is at or above the horizon or top_px's ray is vertical.
  [[nodiscard]] std::optional<double> upright_height_m(cv::Point2f bottom_px,
                                                       cv::Point2f top_px) const;

  /// Fills obs.ground_xy_m, ground_status, bearing_rad from obs.foot_px, and
  /// obs.abs_heading_rad when obs.has_heading. The foot pixel sees the near
  /// edge of the feet; `foot_to_centre_m` moves the ground point that far on
  /// along the horizontal ray, to the robot's centre. With
  /// GroundColumn::kBoxCentre the ground point is that of the pixel (box
  /// centre u, foot v) instead of obs.foot_px (obs.foot_px is left as it is).
  /// With obs.has_heading the offset is foot_to_centre_m - foot_to_centre_cos_m
  /// * cos(obs.rel_heading_rad): which part of the feet is nearest (toes or
  /// heels) depends on where the robot faces. Returns obs.ground_status.
  GroundStatus locate(Observation& obs, double observer_heading_rad,
                      double foot_to_centre_m = 0.0,
                      GroundColumn column = GroundColumn::kFoot,
                      double foot_to_centre_cos_m = 0.0) const;

 private:
  CameraCalibration calib_;
  CameraPose pose_;
  cv::Matx33d r_obs_cam_;  ///< Camera optical axes -> observer axes.
};

/// psi-hat = wrap(rho + psi_obs + bearing) (docs/heading_foot_geometry.md).
double relative_to_absolute(double rel_heading_rad, double observer_heading_rad,
                            double bearing_rad);
/// rho = wrap(psi_robot - (psi_obs + bearing)).
double absolute_to_relative(double abs_heading_rad, double observer_heading_rad,
                            double bearing_rad);

/// Camera configuration (YAML section `camera`). Angles in radians only.
struct CameraConfig {
  std::string calibration_file = "data/camera/sim_1280x720.yaml";
  double height_m = 1.0;
  double pitch_rad = 0.314159;
  double roll_rad = 0.0;
  double yaw_rad = 0.0;
  double observer_heading_rad = 0.0;  ///< Fixed camera: its absolute heading.
  /// Ground distance from the lowest visible robot pixel to the robot's centre
  /// (measured on the sim's robot: docs/heading_foot_geometry.md).
  double foot_to_centre_m = 0.115;
  /// Heading-dependent part of that offset (m): offset = foot_to_centre_m -
  /// foot_to_centre_cos_m * cos(relative heading) when the heading is known.
  double foot_to_centre_cos_m = 0.04;
  /// Column of the ground pixel (key `ground_column`: foot | box_centre).
  GroundColumn ground_column = GroundColumn::kBoxCentre;

  [[nodiscard]] CameraPose pose() const { return {height_m, pitch_rad, roll_rad, yaw_rad}; }
};

/// Keys: calibration_file, height_m [0, 100], pitch_rad / roll_rad / yaw_rad /
/// observer_heading_rad [-pi, pi], foot_to_centre_m [0, 1], foot_to_centre_cos_m
/// [-0.5, 0.5], ground_column
/// (foot | box_centre). Calls m.finish().
CameraConfig parse_camera_config(const config::Map& m);
/// The `camera:` section's keys.
const config::Section<CameraConfig>& camera_config_schema();

}  // namespace twinsight::geometry
