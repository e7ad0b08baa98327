#include "twinsight/sim/camera.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace twinsight::sim {
namespace {

double radial(const std::array<double, 8>& d, double r2) {
  const double r4 = r2 * r2, r6 = r4 * r2;
  return (1.0 + d[0] * r2 + d[1] * r4 + d[4] * r6) / (1.0 + d[5] * r2 + d[6] * r4 + d[7] * r6);
}

}  // namespace

SimCamera::SimCamera(const CameraIntrinsics& intrinsics, const ObserverPose& pose)
    : k_(intrinsics), pose_(pose) {
  // Observer -> camera rotation: columns = camera axes in the observer frame.
  const double p = pose.cam_pitch_rad;
  const Eigen::Vector3d z_c(std::cos(p), 0.0, -std::sin(p));
  const Eigen::Vector3d x_c(0.0, -1.0, 0.0);
  const Eigen::Vector3d y_c = z_c.cross(x_c);
  Eigen::Matrix3d obs_from_cam;
  obs_from_cam.col(0) = x_c;
  obs_from_cam.col(1) = y_c;
  obs_from_cam.col(2) = z_c;
  obs_from_cam = obs_from_cam * Eigen::AngleAxisd(pose.cam_roll_rad, Eigen::Vector3d::UnitZ());
  world_from_observer_ = Eigen::Isometry3d::Identity();
  world_from_observer_.linear() =
      Eigen::AngleAxisd(pose.heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_observer_.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear() = world_from_observer_.linear() * obs_from_cam;
  world_from_cam.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, pose.cam_height_m);
  position_ = world_from_cam.translation();
  cam_from_world_ = world_from_cam.inverse().cast<float>();
  // Monotonic range of r_d(r) = r * radial(r^2).
  double prev = 0.0;
  r2_max_ = 9.0F;
  for (double r = 0.01; r < 3.0; r += 0.01) {
    const double rd = r * radial(k_.distortion, r * r);
    if (rd <= prev) {
      r2_max_ = static_cast<float>((r - 0.02) * (r - 0.02));
      break;
    }
    prev = rd;
  }
}

bool SimCamera::project_camera(const Eigen::Vector3f& c, float& u_px, float& v_px) const {
  if (c.z() < 0.05F) return false;
  const float x = c.x() / c.z(), y = c.y() / c.z();
  const float r2 = x * x + y * y;
  if (r2 > r2_max_) return false;
  const auto& d = k_.distortion;
  const auto rad = static_cast<float>(radial(d, r2));
  const float p1 = static_cast<float>(d[2]), p2 = static_cast<float>(d[3]);
  const float xd = x * rad + 2.0F * p1 * x * y + p2 * (r2 + 2.0F * x * x);
  const float yd = y * rad + p1 * (r2 + 2.0F * y * y) + 2.0F * p2 * x * y;
  u_px = static_cast<float>(k_.fx_px) * xd + static_cast<float>(k_.cx_px);
  v_px = static_cast<float>(k_.fy_px) * yd + static_cast<float>(k_.cy_px);
  return true;
}

bool SimCamera::project(const Eigen::Vector3f& w, float& u_px, float& v_px, float& depth_m) const {
  const Eigen::Vector3f c = cam_from_world_ * w;
  depth_m = c.z();
  return project_camera(c, u_px, v_px);
}

Eigen::Vector2d SimCamera::undistort(double u_px, double v_px) const {
  const auto& d = k_.distortion;
  const double xd = (u_px - k_.cx_px) / k_.fx_px, yd = (v_px - k_.cy_px) / k_.fy_px;
  double x = xd, y = yd;
  for (int it = 0; it < 20; ++it) {
    const double r2 = x * x + y * y;
    const double rad = radial(d, r2);
    const double dx = 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
    const double dy = d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
    x = (xd - dx) / rad;
    y = (yd - dy) / rad;
  }
  return {x, y};
}

Eigen::Vector3d SimCamera::pixel_ray_world(double u_px, double v_px) const {
  const Eigen::Vector2d n = undistort(u_px, v_px);
  const Eigen::Vector3d cam(n.x(), n.y(), 1.0);
  const Eigen::Matrix3d world_from_cam = cam_from_world_.linear().cast<double>().transpose();
  return (world_from_cam * cam).normalized();
}

Eigen::Vector3d SimCamera::world_to_observer(const Eigen::Vector3d& w) const {
  return world_from_observer_.inverse() * w;
}

void SimCamera::write_yaml(const std::string& path) const {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot write camera calibration");
  const cv::Matx33d k(k_.fx_px, 0, k_.cx_px, 0, k_.fy_px, k_.cy_px, 0, 0, 1);
  cv::Mat dist(1, 8, CV_64F);
  for (int i = 0; i < 8; ++i) dist.at<double>(0, i) = k_.distortion[static_cast<std::size_t>(i)];
  fs << "camera_matrix" << cv::Mat(k);
  fs << "distortion_coefficients" << dist;
  fs << "image_width" << k_.width_px;
  fs << "image_height" << k_.height_px;
}

SimCamera SimCamera::scaled(int width_px, int height_px) const {
  CameraIntrinsics k = k_;
  const double sx = static_cast<double>(width_px) / k_.width_px;
  const double sy = static_cast<double>(height_px) / k_.height_px;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px *= sx;
  k.cx_px = (k_.cx_px + 0.5) * sx - 0.5;
  k.fy_px *= sy;
  k.cy_px = (k_.cy_px + 0.5) * sy - 0.5;
  return {k, pose_};
}

}  // namespace twinsight::sim
