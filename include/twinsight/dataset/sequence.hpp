// Reader of recorded/synthetic sequences (docs/sequence_format.md). Plain data;
// loading throws std::runtime_error naming the file (start-up / offline only).
// Thread-compatible.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/core/time.hpp"

namespace twinsight::dataset {

struct FrameInfo {
  int frame = 0;
  TimeNs stamp_ns = 0;
  double observer_x_m = 0.0, observer_y_m = 0.0, observer_heading_rad = 0.0;
  double cam_height_m = 0.0, cam_pitch_rad = 0.0, cam_roll_rad = 0.0;
};

/// Ground truth of one robot in one frame.
struct RobotTruth {
  int frame = 0;
  int robot_id = 0;
  double visible_fraction = 0.0;  ///< 0 = not visible.
  cv::Rect2f box;                 ///< Visible box, pixels.
  cv::Point2f foot_px;            ///< True bottom pixel.
  cv::Point2d ground_xy_m;        ///< Observer frame.
  double abs_heading_rad = 0.0;
  double rel_heading_rad = 0.0;
  bool fallen = false;
};

/// One broadcast heading as sent through the network model.
struct HeadingRecord {
  int robot_id = 0;
  TimeNs send_stamp_ns = 0;    ///< Observer clock.
  TimeNs recv_stamp_ns = 0;    ///< Observer clock (meaningless when lost).
  TimeNs sender_stamp_ns = 0;  ///< Sender's clock (with its offset).
  double heading_rad = 0.0;
  bool lost = false;
};

struct Sequence {
  std::string dir;
  std::vector<FrameInfo> frames;                ///< In frame order, frames[i].frame == i.
  std::vector<std::vector<RobotTruth>> truth;   ///< truth[i]: robots of frame i.
  std::vector<HeadingRecord> headings;          ///< In file order; empty if no headings.csv.
  /// Robots of the other team (meta.yaml opponent_ids): seen, never broadcasting.
  std::vector<int> opponent_ids;

  [[nodiscard]] bool is_opponent(int robot_id) const;

  [[nodiscard]] std::string frame_path(int frame) const;
  [[nodiscard]] std::string camera_path() const { return dir + "/camera.yaml"; }
  /// Loads a frame image (BGR); empty Mat if missing.
  [[nodiscard]] cv::Mat load_frame(int frame) const;
};

/// Loads frames.csv and (when present) gt.csv and headings.csv from `dir` (a recording
/// without gt.csv has empty truth).
Sequence load_sequence(const std::string& dir);

}  // namespace twinsight::dataset
