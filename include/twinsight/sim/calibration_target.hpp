// A planar calibration target (a chessboard) rendered through the sim's camera model
// (pinhole + OpenCV's rational distortion, sim/camera.hpp) at known poses, so that a
// calibration can be checked against the true intrinsics.
//
// Frames: board (x along the columns, y along the rows, z = x cross y; metres, origin at the
// board's outer top-left corner of the squares); camera (OpenCV: x right, y down, z along the
// optical axis). Pure; TargetRenderer is immutable after construction (thread-compatible).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/sim/camera.hpp"

namespace twinsight::sim {

/// A board of squares_x by squares_y squares (inner corners: squares_x - 1 by
/// squares_y - 1), with a white margin around it. Plain data.
struct Chessboard {
  int squares_x = 10;
  int squares_y = 7;
  double square_m = 0.06;
  double margin_m = 0.04;
  /// When not empty: an 8-bit grey picture of the squares area (e.g. a ChArUco board, its
  /// top-left pixel at the board origin) drawn, bilinearly, instead of the black and white
  /// squares.
  cv::Mat1b texture;
};

/// Where the board is: p_camera = rotation * p_board + translation_m. Plain data.
struct BoardPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_m = Eigen::Vector3d(0.0, 0.0, 1.0);
};

/// Sensor effects on a target render. Plain data.
struct TargetEffects {
  double noise_sigma = 2.0;    ///< Grey levels (8 bit), Gaussian.
  double blur_sigma_px = 0.6;  ///< Optics blur; 0 = none.
};

/// Renders boards through one camera's intrinsics (the pose in `CameraIntrinsics` is unused).
class TargetRenderer {
 public:
  explicit TargetRenderer(const CameraIntrinsics& intrinsics);

  /// 8UC3 image of the board at `pose` in front of a grey textured wall; 2x2 supersampled,
  /// then blurred and noised by `effects` (noise drawn from `seed`: deterministic).
  [[nodiscard]] cv::Mat render(const Chessboard& board, const BoardPose& pose,
                               const TargetEffects& effects, std::uint64_t seed) const;

  /// Pixel of a point in camera coordinates with the camera's distortion; false when it is
  /// behind the camera or outside the distortion model's monotonic range.
  bool project(const Eigen::Vector3d& p_camera, cv::Point2d& px) const;

  /// `count` board poses, deterministic from `seed`, whose inner corners all lie inside the
  /// image (10 px margin): board centres spread over a grid of image cells, corners and
  /// edges included, at distances where the board spans 30-60 % of the image width, tilted
  /// up to about 40 degrees about both board axes.
  [[nodiscard]] std::vector<BoardPose> spread_poses(const Chessboard& board, int count,
                                                    std::uint64_t seed) const;

  [[nodiscard]] const CameraIntrinsics& intrinsics() const { return k_; }

 private:
  CameraIntrinsics k_;
  SimCamera camera_;
  cv::Mat2f rays_;  ///< Undistorted normalised (x, y) per sub-sample, 2x the image size.

  [[nodiscard]] bool corners_inside(const Chessboard& board, const BoardPose& pose) const;
};

}  // namespace twinsight::sim
