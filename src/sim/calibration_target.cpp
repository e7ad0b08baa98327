#include "twinsight/sim/calibration_target.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace twinsight::sim {
namespace {

constexpr double kBlack = 35.0, kWhite = 220.0;

/// Bilinear lookup at (fx, fy) in [0, 1) of the texture's width and height.
double texture_grey(const cv::Mat1b& t, double fx, double fy) {
  const double x = std::clamp(fx * t.cols - 0.5, 0.0, t.cols - 1.0);
  const double y = std::clamp(fy * t.rows - 0.5, 0.0, t.rows - 1.0);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, t.cols - 1), y1 = std::min(y0 + 1, t.rows - 1);
  const double ax = x - x0, ay = y - y0;
  const double top = (1 - ax) * t(y0, x0) + ax * t(y0, x1);
  const double bottom = (1 - ax) * t(y1, x0) + ax * t(y1, x1);
  const double g = (1 - ay) * top + ay * bottom;  // 0..255 -> the board's ink and paper
  return kBlack + (kWhite - kBlack) * g / 255.0;
}

/// Grey level of the board (squares and margin) at board point (x, y); -1 off the board.
double board_grey(const Chessboard& b, double x, double y) {
  const double w = b.squares_x * b.square_m, h = b.squares_y * b.square_m;
  if (x < -b.margin_m || y < -b.margin_m || x > w + b.margin_m || y > h + b.margin_m) {
    return -1.0;
  }
  if (x < 0.0 || y < 0.0 || x >= w || y >= h) return kWhite;
  if (!b.texture.empty()) return texture_grey(b.texture, x / w, y / h);
  const auto i = static_cast<long>(std::floor(x / b.square_m));
  const auto j = static_cast<long>(std::floor(y / b.square_m));
  return (i + j) % 2 == 0 ? kBlack : kWhite;
}

/// The wall behind the board: a smooth grey pattern of the ray direction.
double wall_grey(double x, double y) {
  return 110.0 + 25.0 * std::sin(6.0 * x + 1.0) * std::sin(4.0 * y + 2.0);
}

Eigen::Matrix3d tilt(double about_x_rad, double about_y_rad, double about_z_rad) {
  return (Eigen::AngleAxisd(about_x_rad, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(about_y_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(about_z_rad, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

}  // namespace

TargetRenderer::TargetRenderer(const CameraIntrinsics& intrinsics)
    : k_(intrinsics), camera_(intrinsics, ObserverPose{}) {
  rays_.create(2 * k_.height_px, 2 * k_.width_px);
  for (int v = 0; v < rays_.rows; ++v) {
    for (int u = 0; u < rays_.cols; ++u) {
      const Eigen::Vector2d n = camera_.undistort(0.5 * u - 0.25, 0.5 * v - 0.25);
      rays_(v, u) = cv::Vec2f(static_cast<float>(n.x()), static_cast<float>(n.y()));
    }
  }
}

cv::Mat TargetRenderer::render(const Chessboard& board, const BoardPose& pose,
                               const TargetEffects& effects, std::uint64_t seed) const {
  const Eigen::Vector3d normal = pose.rotation.col(2);
  const double nt = normal.dot(pose.translation_m);
  const Eigen::Matrix3d board_from_cam = pose.rotation.transpose();
  cv::Mat1f grey(k_.height_px, k_.width_px);
  for (int v = 0; v < k_.height_px; ++v) {
    for (int u = 0; u < k_.width_px; ++u) {
      double sum = 0.0;
      for (int s = 0; s < 4; ++s) {
        const cv::Vec2f n = rays_(2 * v + s / 2, 2 * u + s % 2);
        const Eigen::Vector3d ray(n[0], n[1], 1.0);
        const double denom = normal.dot(ray);
        double g = -1.0;
        if (std::abs(denom) > 1e-12 && nt / denom > 0.0) {
          const Eigen::Vector3d b = board_from_cam * (ray * (nt / denom) - pose.translation_m);
          g = board_grey(board, b.x(), b.y());
        }
        sum += g >= 0.0 ? g : wall_grey(n[0], n[1]);
      }
      grey(v, u) = static_cast<float>(0.25 * sum);
    }
  }
  if (effects.blur_sigma_px > 0.0) {
    cv::GaussianBlur(grey, grey, cv::Size(0, 0), effects.blur_sigma_px);
  }
  cv::Mat1f noise(grey.size());
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, effects.noise_sigma);
  grey += noise;
  cv::Mat grey8, bgr;
  grey.convertTo(grey8, CV_8U);  // rounds and saturates
  cv::cvtColor(grey8, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

bool TargetRenderer::project(const Eigen::Vector3d& p_camera, cv::Point2d& px) const {
  float u = 0.0F, v = 0.0F;
  if (!camera_.project_camera(p_camera.cast<float>(), u, v)) return false;
  px = cv::Point2d(u, v);
  return true;
}

bool TargetRenderer::corners_inside(const Chessboard& board, const BoardPose& pose) const {
  const double margin = 10.0;
  for (int j = 1; j < board.squares_y; ++j) {
    for (int i = 1; i < board.squares_x; ++i) {
      const Eigen::Vector3d p_board(i * board.square_m, j * board.square_m, 0.0);
      cv::Point2d px;
      if (!project(pose.rotation * p_board + pose.translation_m, px)) return false;
      if (px.x < margin || px.y < margin || px.x > k_.width_px - 1 - margin ||
          px.y > k_.height_px - 1 - margin) {
        return false;
      }
    }
  }
  return true;
}

std::vector<BoardPose> TargetRenderer::spread_poses(const Chessboard& board, int count,
                                                    std::uint64_t seed) const {
  constexpr int kCellsX = 4, kCellsY = 3;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double w_m = board.squares_x * board.square_m, h_m = board.squares_y * board.square_m;
  const Eigen::Vector3d centre_board(0.5 * w_m, 0.5 * h_m, 0.0);
  std::vector<BoardPose> poses;
  for (int draw = 0; static_cast<int>(poses.size()) < count && draw < 20 * count; ++draw) {
    const int cell = static_cast<int>(poses.size()) % (kCellsX * kCellsY);
    double u = (cell % kCellsX + unit(rng)) / kCellsX * k_.width_px;
    double v = (cell / kCellsX + unit(rng)) / kCellsY * k_.height_px;
    const double span = 0.3 + 0.3 * unit(rng);  // board width / image width
    double distance = w_m * k_.fx_px / (span * k_.width_px);
    BoardPose pose;
    pose.rotation = tilt((unit(rng) - 0.5) * 1.4, (unit(rng) - 0.5) * 1.4, (unit(rng) - 0.5) * 0.5);
    for (int attempt = 0; attempt < 40; ++attempt) {
      const Eigen::Vector2d n = camera_.undistort(u, v);
      const Eigen::Vector3d dir = Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
      pose.translation_m = distance * dir - pose.rotation * centre_board;
      if (corners_inside(board, pose)) {
        poses.push_back(pose);
        break;
      }
      u += 0.12 * (k_.cx_px - u);  // towards the centre and a little farther away
      v += 0.12 * (k_.cy_px - v);
      distance *= 1.04;
    }
  }
  return poses;
}

}  // namespace twinsight::sim
