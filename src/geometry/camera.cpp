#include "twinsight/geometry/camera.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "twinsight/core/angle.hpp"
#include "twinsight/geometry/rotation.hpp"

namespace twinsight::geometry {
namespace {

cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& path,
                    std::initializer_list<const char*> keys, std::string& used_key) {
  for (const char* k : keys) {
    const cv::FileNode n = fs[k];
    if (n.empty() || n.isNone()) continue;
    used_key = k;
    cv::Mat m;
    try {
      n >> m;
    } catch (const cv::Exception& e) {
      throw CalibrationError(path + ": " + k + ": not a matrix (" + e.what() + ")");
    }
    if (m.empty()) throw CalibrationError(path + ": " + k + ": empty or not a matrix");
    m.convertTo(m, CV_64F);
    return m;
  }
  std::string names;
  for (const char* k : keys) names += (names.empty() ? "" : " or ") + std::string(k);
  throw CalibrationError(path + ": missing key " + names);
}

int read_int(const cv::FileStorage& fs, const std::string& path, const char* key) {
  const cv::FileNode n = fs[key];
  if (n.empty() || n.isNone()) throw CalibrationError(path + ": missing key " + key);
  if (!n.isInt() && !n.isReal()) throw CalibrationError(path + ": " + key + ": not a number");
  const int v = static_cast<int>(n.real());
  if (v <= 0 || v > 100000) {
    throw CalibrationError(path + ": " + key + ": got " + std::to_string(v) +
                           ", expected a positive image size in pixels");
  }
  return v;
}

}  // namespace

CameraCalibration CameraCalibration::load(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) {
      throw CalibrationError(path + ": cannot open calibration file");
    }
  } catch (const cv::Exception& e) {
    throw CalibrationError(path + ": cannot parse calibration file (" + e.what() + ")");
  }
  CameraCalibration c;
  std::string key;
  const cv::Mat k = read_matrix(fs, path, {"camera_matrix", "cameraMatrix"}, key);
  if (k.rows != 3 || k.cols != 3) {
    throw CalibrationError(path + ": " + key + ": got " + std::to_string(k.rows) + "x" +
                           std::to_string(k.cols) + ", expected a 3x3 matrix");
  }
  c.camera_matrix = cv::Matx33d(k.ptr<double>());
  if (!(c.camera_matrix(0, 0) > 0.0) || !(c.camera_matrix(1, 1) > 0.0) ||
      c.camera_matrix(2, 2) != 1.0 || c.camera_matrix(1, 0) != 0.0 ||
      c.camera_matrix(2, 0) != 0.0 || c.camera_matrix(2, 1) != 0.0) {
    throw CalibrationError(path + ": " + key +
                           ": expected [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  }
  const cv::Mat d =
      read_matrix(fs, path, {"distortion_coefficients", "distCoeffs"}, key);
  const int n = static_cast<int>(d.total());
  if ((d.rows != 1 && d.cols != 1) || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)) {
    throw CalibrationError(path + ": " + key + ": got " + std::to_string(d.rows) + "x" +
                           std::to_string(d.cols) + ", expected 1xN with N in {4,5,8,12,14}");
  }
  c.distortion = d.reshape(1, 1).clone();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(c.distortion.at<double>(0, i))) {
      throw CalibrationError(path + ": " + key + ": non-finite coefficient");
    }
  }
  c.image_width_px = read_int(fs, path, "image_width");
  c.image_height_px = read_int(fs, path, "image_height");
  return c;
}

void CameraCalibration::save(const std::string& path) const {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw CalibrationError(path + ": cannot write calibration file");
  fs << "image_width" << image_width_px;
  fs << "image_height" << image_height_px;
  fs << "camera_matrix" << cv::Mat(camera_matrix);
  fs << "distortion_coefficients" << distortion;
}

CameraModel::CameraModel(CameraCalibration calibration, const CameraPose& pose)
    : calib_(std::move(calibration)) {
  set_pose(pose);
}

void CameraModel::set_pose(const CameraPose& pose) {
  pose_ = pose;
  // Columns: optical x (right) = -y_obs, optical y (down) = -z_obs, optical z = +x_obs.
  const cv::Matx33d r0(0, 0, 1,  //
                       -1, 0, 0,  //
                       0, -1, 0);
  r_obs_cam_ = rot_z(pose.yaw_rad) * rot_y(pose.pitch_rad) * rot_x(pose.roll_rad) * r0;
}

cv::Vec3d CameraModel::pixel_ray(cv::Point2f px) const {
  std::vector<cv::Point2f> src{px}, dst;
  cv::undistortPoints(src, dst, calib_.camera_matrix, calib_.distortion, cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50,
                                       1e-9));
  const cv::Vec3d ray = r_obs_cam_ * cv::Vec3d(dst[0].x, dst[0].y, 1.0);
  return cv::normalize(ray);
}

std::optional<cv::Point2d> CameraModel::pixel_to_ground(cv::Point2f px) const {
  const cv::Vec3d ray = pixel_ray(px);
  if (ray[2] > -1e-9 || pose_.height_m <= 0.0) return std::nullopt;
  const double t = pose_.height_m / -ray[2];
  return cv::Point2d(t * ray[0], t * ray[1]);
}

std::optional<double> CameraModel::upright_height_m(cv::Point2f bottom_px,
                                                    cv::Point2f top_px) const {
  const std::optional<cv::Point2d> g = pixel_to_ground(bottom_px);
  if (!g) return std::nullopt;
  const cv::Vec3d ray = pixel_ray(top_px);
  const double horizontal = std::hypot(ray[0], ray[1]);
  if (horizontal < 1e-9) return std::nullopt;
  const double t = std::hypot(g->x, g->y) / horizontal;
  return pose_.height_m + t * ray[2];
}

std::optional<cv::Point2f> CameraModel::point_to_pixel(const cv::Vec3d& p_m) const {
  const cv::Vec3d rel = p_m - cv::Vec3d(0, 0, pose_.height_m);
  const cv::Vec3d pc = r_obs_cam_.t() * rel;
  if (pc[2] <= 1e-9) return std::nullopt;
  std::vector<cv::Point3d> obj{cv::Point3d(pc[0], pc[1], pc[2])};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), calib_.camera_matrix,
                    calib_.distortion, img);
  return cv::Point2f(static_cast<float>(img[0].x), static_cast<float>(img[0].y));
}

std::optional<cv::Point2f> CameraModel::ground_to_pixel(cv::Point2d xy_m) const {
  return point_to_pixel(cv::Vec3d(xy_m.x, xy_m.y, 0.0));
}

double CameraModel::bearing(cv::Point2f px) const {
  const cv::Vec3d ray = pixel_ray(px);
  return std::atan2(ray[1], ray[0]);
}

std::optional<double> CameraModel::horizon_v_px(double u_px) const {
  const double h = calib_.image_height_px > 0 ? calib_.image_height_px : 1000.0;
  double lo = -0.5 * h, hi = 1.5 * h;  // z(lo) should be > 0 (sky), z(hi) < 0 (ground).
  auto z = [&](double v) {
    return pixel_ray(cv::Point2f(static_cast<float>(u_px), static_cast<float>(v)))[2];
  };
  double zlo = z(lo), zhi = z(hi);
  if (!(zlo > 0.0 && zhi < 0.0)) return std::nullopt;
  for (int i = 0; i < 60 && hi - lo > 1e-4; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (z(mid) > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

GroundStatus CameraModel::locate(Observation& obs, double observer_heading_rad,
                                 double foot_to_centre_m, GroundColumn column,
                                 double foot_to_centre_cos_m) const {
  cv::Point2f px = obs.foot_px;
  if (column == GroundColumn::kBoxCentre && obs.box.width > 0.0F &&
      std::isfinite(obs.box.x + 0.5F * obs.box.width)) {
    px.x = obs.box.x + 0.5F * obs.box.width;
  }
  obs.bearing_rad = bearing(px);
  const auto g = pixel_to_ground(px);
  if (!g) {
    obs.ground_status = GroundStatus::kAboveHorizon;
    obs.ground_xy_m = {};
  } else {
    obs.ground_status = GroundStatus::kValid;
    const double d = std::hypot(g->x, g->y);
    const double off =
        foot_to_centre_m -
        (obs.has_heading ? foot_to_centre_cos_m * std::cos(obs.rel_heading_rad) : 0.0);
    obs.ground_xy_m = d > 1e-9 ? *g * (std::max(0.0, d + off) / d) : *g;
    obs.bearing_rad = std::atan2(g->y, g->x);
  }
  if (obs.has_heading) {
    obs.abs_heading_rad =
        relative_to_absolute(obs.rel_heading_rad, observer_heading_rad, obs.bearing_rad);
  }
  return obs.ground_status;
}

double relative_to_absolute(double rel_heading_rad, double observer_heading_rad,
                            double bearing_rad) {
  return wrap_angle(rel_heading_rad + observer_heading_rad + bearing_rad);
}

double absolute_to_relative(double abs_heading_rad, double observer_heading_rad,
                            double bearing_rad) {
  return wrap_angle(abs_heading_rad - (observer_heading_rad + bearing_rad));
}

namespace {
const config::Choices<GroundColumn> kGroundColumns = {{"foot", GroundColumn::kFoot},
                                                      {"box_centre", GroundColumn::kBoxCentre}};
}  // namespace

const config::Section<CameraConfig>& camera_config_schema() {
  using C = CameraConfig;
  static const auto s =
      config::Section<C>()
          .text("calibration_file", &C::calibration_file, "OpenCV FileStorage calibration",
                config::Restart::kRestart)
          .number("height_m", &C::height_m, 0.0, 100.0, "m", "optical centre above the ground")
          .number("pitch_rad", &C::pitch_rad, -kPi, kPi, "rad", "> 0 looks down")
          .number("roll_rad", &C::roll_rad, -kPi, kPi, "rad", "")
          .number("yaw_rad", &C::yaw_rad, -kPi, kPi, "rad",
                  "> 0 looks left of the observer's x axis")
          .number("observer_heading_rad", &C::observer_heading_rad, -kPi, kPi, "rad",
                  "fixed camera: its absolute heading psi_obs")
          .number("foot_to_centre_m", &C::foot_to_centre_m, 0.0, 1.0, "m",
                  "lowest visible pixel -> robot centre along the ray")
          .number("foot_to_centre_cos_m", &C::foot_to_centre_cos_m, -0.5, 0.5, "m",
                  "... minus this x cos(relative heading) when the heading is known")
          .choice("ground_column", &C::ground_column, kGroundColumns,
                  "bearing of the ground point from the foot (lowest row) or the box centre "
                  "(body axis)");
  return s;
}

CameraConfig parse_camera_config(const config::Map& m) { return camera_config_schema().parse(m); }

}  // namespace twinsight::geometry
