// The foot stage alone, replayed on the detector boxes of a `twinsight eval
// --out` run (its robot_frames.csv): for tuning the foot stage without running
// the detector again. Frames go through FootDetector::observe_frame in order
// (so the field-colour estimate sees what the pipeline saw) and every box of a
// frame is refined with the frame's other boxes as `others`, as the pipeline
// does (the pipeline also has its false positives' boxes there, which
// robot_frames.csv does not list; with none, the rates are the eval's). Offline tool code; throws
// std::runtime_error naming the file (and line, column) on bad input. Thread-compatible.
#pragma once
#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "twinsight/core/observation.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/foot/foot.hpp"

namespace twinsight::eval {

/// One detected robot of robot_frames.csv: a row with a box and a true foot.
struct FootBox {
  int frame = 0;
  int robot_id = 0;
  double visible_fraction = 0.0;
  cv::Point2f true_foot_px;
  cv::Rect2f box;
  bool counted = true;  ///< In Table 1's foot count (the file's `counted`; true if absent).
};

/// The rows of `path` (robot_frames.csv, eval/robot_frames_csv.hpp) that have
/// a box, in file order. Throws naming the file, line and column.
std::vector<FootBox> read_foot_boxes(const std::string& path);

struct FootReplayRow {
  FootBox in;
  cv::Point2f foot_px;
  FootStatus status = FootStatus::kNotComputed;
  double error_px = 0.0;  ///< Distance of foot_px from in.true_foot_px.
};

struct FootReplay {
  std::vector<FootReplayRow> rows;  ///< Every box, in frame order.
  int counted = 0;                  ///< Rows of counted robots (Table 1's foot_total).
  int ok = 0;                       ///< ... of them within the tolerance (foot_ok).
  [[nodiscard]] double rate() const {
    return counted == 0 ? 0.0 : static_cast<double>(ok) / static_cast<double>(counted);
  }
};

/// Runs the foot stage of `config` over the frames of `seq` (every frame, in
/// order, boxes or not) and refines `boxes`. Throws naming the image file when
/// a frame with boxes cannot be read.
FootReplay replay_foot(const dataset::Sequence& seq, const std::vector<FootBox>& boxes,
                       const foot::FootConfig& config, double tolerance_px = 8.0);

/// The rows as CSV: frame, robot_id, visible_fraction, true_foot_u_px,
/// true_foot_v_px, box_x_px, box_y_px, box_w_px, box_h_px, foot_u_px,
/// foot_v_px, foot_status (as robot_frames.csv), foot_error_px, counted.
void write_foot_replay_csv(const FootReplay& r, std::ostream& os);

}  // namespace twinsight::eval
