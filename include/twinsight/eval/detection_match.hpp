// One frame's detections against its ground truth: the single rule that both
// `twinsight eval` (eval::Scorer) and `twinsight detect --eval` use for
// detection success, false positives and fallen robots (docs/evaluation.md,
// "Definitions"). Pure, single-threaded (thread-compatible).
//
// Rule (ignore regions as in MOTChallenge / Caltech Pedestrian):
// - eligible robot: upright, visible_fraction >= min_visible_fraction, ground
//   distance in [min_distance_m, max_distance_m];
// - upright visible robots (any visibility or distance) and detections are
//   matched one-to-one by the Hungarian method on 1 - IoU (visible box), pairs
//   under min_iou forbidden; a detection matched to an eligible robot is a
//   true positive (the robot is detected);
// - every other detection is a *strict* false positive; it is *ignored*
//   (neither true nor false positive) when it is a detection of a real robot
//   that no true positive took (that robot, if eligible, is a miss: a
//   localisation error in the sense of Hoiem et al., ECCV 2012, is counted
//   once): it is matched to a non-eligible upright robot,
//   or it overlaps the visible box B of an upright or fallen robot without a
//   true positive with IoU >= ignore_min_iou, or it is that robot's full-body
//   (amodal) box: it holds at least ignore_min_cover of B, and B fills at
//   least ignore_min_cover * v of it (v = visible_fraction; i.e. it is at most
//   1 / ignore_min_cover times the robot's estimated full area |B| / v);
// - a false positive (rule) is a strict false positive that is not ignored:
//   a detection of no robot, or a second detection of a robot already found;
// - fallen robot (>= min_visible_fraction visible) detected: some detection has
//   IoU >= fallen_min_iou with its box.
#pragma once
#include <vector>

#include <opencv2/core/types.hpp>

#include "twinsight/dataset/sequence.hpp"

namespace twinsight::eval {

struct MatchOptions {
  double min_iou = 0.5;
  double min_visible_fraction = 0.5;
  double min_distance_m = 1.0;
  double max_distance_m = 6.0;
  double ignore_min_iou = 0.3;
  double ignore_min_cover = 0.5;  ///< Amodal test, see above.
  double fallen_min_iou = 0.3;
};

enum class TruthClass { kInvisible, kEligible, kNotEligible, kFallen, kFallenHidden };
enum class DetectionClass { kTruePositive, kIgnored, kFalsePositive };

struct FrameMatch {
  std::vector<TruthClass> truth_class;  ///< Per truth entry.
  std::vector<int> det_of_truth;        ///< Per truth entry: matched detection or -1.
  std::vector<int> truth_of_det;        ///< Per detection: matched truth entry or -1.
  std::vector<DetectionClass> det_class;
  std::vector<char> fallen_hit;         ///< Per truth entry: 1 = fallen robot detected.
  int eligible = 0, detected = 0;
  int false_positives = 0;         ///< Rule: detections of no robot (or duplicates).
  int false_positives_strict = 0;  ///< Every detection that is not a true positive.
  int ignored = 0;                 ///< = strict - rule.
  int fallen = 0, fallen_detected = 0;
};

/// Classifies one frame's detections (`boxes`, pixels) against `truth`.
FrameMatch match_detections(const std::vector<dataset::RobotTruth>& truth,
                            const std::vector<cv::Rect2f>& boxes, const MatchOptions& options = {});

}  // namespace twinsight::eval
