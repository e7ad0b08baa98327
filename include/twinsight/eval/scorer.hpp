// Scores the pipeline's per-frame output against a sequence's ground truth,
// reporting the paper's Table 1 (detection, foot, heading, identification)
// plus ground error and MOT metrics. Pure, single-threaded (thread-compatible).
//
// Definitions (docs/evaluation.md):
// - eligible robot: visible_fraction >= min_visible_fraction and ground
//   distance in [min_distance_m, max_distance_m]; detection success = eligible
//   robots matched by a detection (Hungarian on IoU, IoU >= min_iou).
// - detections: classified by eval::match_detections (detection_match.hpp),
//   the one rule `twinsight detect --eval` uses too: false_positives counts
//   detections of no robot (and second detections of a found robot);
//   false_positives_strict every detection that is not a true positive;
//   ignored_detections the difference (detections of robots that are not
//   eligible or not found: partly visible, too near or far, fallen).
// - fallen: fallen robots >= min_visible_fraction visible that some detection
//   overlaps with IoU >= fallen_min_iou.
// - foot success: matched robots whose foot pixel is within foot_tolerance_px
//   (Euclidean) of the true bottom pixel; heading success: matched robots with
//   a heading whose relative heading error is below heading_tolerance_rad.
// - identification: a frame counts when it holds at least one matched robot
//   whose tracklet carries a label; it is right when every such label is the
//   robot's id. An identity switch is a change of the label a robot carries
//   between two frames where it carries one.
#pragma once
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/detection_match.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/pipeline/frame_processor.hpp"

namespace twinsight::eval {

struct ScoreOptions {
  /// Eligible robots, detection success, false positives, fallen robots
  /// (min_iou, min_visible_fraction, min/max_distance_m, ignore_*, fallen_min_iou).
  MatchOptions match;
  double foot_tolerance_px = 8.0;
  double heading_tolerance_rad = 18.0 * 3.14159265358979323846 / 180.0;
  double ground_min_distance_m = 1.0;
  double ground_max_distance_m = 5.0;
  /// Robots of the other team: detected and scored like any robot, but any label
  /// they carry is wrong (opponent_labelled_frames) and they have no identity switches.
  std::vector<int> opponent_ids;
};

/// What one ground-truth robot was in one frame, for the plots (eval/plots.hpp).
enum class RobotFrameState : std::uint8_t {
  kNotVisible,  ///< No visible pixel.
  kMissed,      ///< Eligible (bar's robot), matched by no detection (IoU >= min_iou).
  kNotCounted,  ///< Visible but not eligible (< 50 % visible, out of range), not detected.
  kUnlabelled,  ///< Detected; its tracklet carried no label (or no tracklet).
  kRight,       ///< Its tracklet carried the robot's id.
  kWrong,       ///< Its tracklet carried another robot's id.
};

/// One robot in one frame; every truth robot of every frame, any distance or
/// visibility (no metric of Table1 reads these). Errors are NaN when not measured.
struct RobotFrame {
  int frame = 0;
  int robot_id = 0;
  double distance_m = 0.0;  ///< True ground distance from the observer.
  bool fallen = false;
  RobotFrameState state = RobotFrameState::kNotVisible;
  int label = -1;  ///< Label its tracklet carried; -1 none.
  double visible_fraction = 0.0;
  cv::Point2f true_foot_px{0.0F, 0.0F};
  // Of the matched detection (NaN / kNotComputed when unmatched):
  cv::Rect2f box;                       ///< Detector box, pixels (empty when unmatched).
  cv::Point2f foot_px{std::numeric_limits<float>::quiet_NaN(),
                      std::numeric_limits<float>::quiet_NaN()};
  FootStatus foot_status = FootStatus::kNotComputed;
  double true_rel_heading_rad = 0.0;
  double rel_heading_rad = std::numeric_limits<double>::quiet_NaN();  ///< Estimated.
  double heading_error_rad = std::numeric_limits<double>::quiet_NaN();  ///< |rho error|.
  double foot_error_px = std::numeric_limits<double>::quiet_NaN();      ///< Euclidean.
  double ground_error_m = std::numeric_limits<double>::quiet_NaN();     ///< Valid ground points.
  bool counted = false;  ///< An eligible robot: in Table 1's detection, foot, heading and ground counts.
};

struct Table1 {
  int frames = 0;
  int eligible = 0, detected = 0;
  int false_positives = 0;         ///< Rule (detections of no robot).
  int false_positives_strict = 0;  ///< Every detection that is not a true positive.
  int ignored_detections = 0;      ///< strict - rule.
  int fallen_frames = 0, fallen_detected = 0;
  int foot_total = 0, foot_ok = 0;
  int heading_total = 0, heading_ok = 0;
  double heading_abs_error_sum_rad = 0.0;
  int ground_total = 0;
  std::vector<double> ground_rel_errors;  ///< |error| / distance, robots 1..5 m.
  int id_frames = 0, id_frames_right = 0;
  std::map<int, int> id_switches;         ///< Per robot.
  std::map<int, int> id_labelled_frames;  ///< Per robot: frames it carried a label.
  int opponent_frames = 0;           ///< Detected opponents with a tracklet, robot-frames.
  int opponent_labelled_frames = 0;  ///< Of those, carrying a teammate's label.
  std::vector<RobotFrame> robot_frames;   ///< Per robot per frame, for the plots.

  [[nodiscard]] double detection_rate() const { return eligible ? double(detected) / eligible : 0; }
  [[nodiscard]] double fp_per_1000_frames() const { return frames ? 1000.0 * false_positives / frames : 0; }
  [[nodiscard]] double fp_strict_per_1000_frames() const { return frames ? 1000.0 * false_positives_strict / frames : 0; }
  [[nodiscard]] double fallen_rate() const { return fallen_frames ? double(fallen_detected) / fallen_frames : 0; }
  [[nodiscard]] double foot_rate() const { return foot_total ? double(foot_ok) / foot_total : 0; }
  [[nodiscard]] double heading_rate() const { return heading_total ? double(heading_ok) / heading_total : 0; }
  [[nodiscard]] double heading_mae_rad() const { return heading_total ? heading_abs_error_sum_rad / heading_total : 0; }
  [[nodiscard]] double ground_median_rel_error() const;
  [[nodiscard]] double id_rate() const { return id_frames ? double(id_frames_right) / id_frames : 0; }
  [[nodiscard]] int total_id_switches() const;
  [[nodiscard]] double opponent_mislabel_rate() const {
    return opponent_frames ? double(opponent_labelled_frames) / opponent_frames : 0;
  }
};

class Scorer {
 public:
  explicit Scorer(ScoreOptions options = {}) : opt_(options) {}
  /// Adds one frame: `truth` of frame index `frame` and what the pipeline made of it.
  /// `robot_of_tracklet` maps tracklet ids to robot labels (-1 none).
  void add_frame(int frame, const std::vector<dataset::RobotTruth>& truth,
                 const pipeline::FrameOutput& out, const std::map<int, int>& robot_of_tracklet);

  [[nodiscard]] const Table1& table() const { return t_; }
  /// Ground truth and tracker output as MOTChallenge rows (eligible robots; confirmed tracklets).
  [[nodiscard]] const std::vector<metrics::MotRow>& mot_gt() const { return gt_rows_; }
  [[nodiscard]] const std::vector<metrics::MotRow>& mot_result() const { return res_rows_; }

 private:
  [[nodiscard]] bool is_opponent(int robot_id) const;
  /// One frame's "all labels right" verdict, built robot by robot.
  struct IdVerdict {
    bool counted = false;
    bool right = true;
  };
  /// One robot's label this frame (-1: none) into the identification counts and `id`.
  void add_label(int robot_id, int label, IdVerdict& id);

  ScoreOptions opt_;
  Table1 t_;
  std::map<int, int> last_label_;  ///< Per robot: label it carried last.
  std::vector<metrics::MotRow> gt_rows_, res_rows_;
};

/// Markdown table comparing with the paper's Table 1.
std::string format_markdown(const Table1& t, const metrics::SequenceReport& mot);
/// The same figures as one JSON object on one line (nlohmann::ordered_json, keys in a fixed
/// order): counts exact, rates and errors to 6 significant digits (fractions, not percent).
std::string format_json(const Table1& t, const metrics::SequenceReport& mot);

}  // namespace twinsight::eval
