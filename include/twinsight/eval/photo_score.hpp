// Detections on labelled photos (CSV labels, detect/labels.hpp) scored as in
// PASCAL VOC: recall, precision and average precision at IoU >= 0.5, with
// `ignore` boxes honoured. Plain data + pure functions; thread-compatible.
//
// Rule per photo (match_photo):
// - detections are taken in descending score (ties: top-left first); each is a
//   true positive when its best-IoU `robot` box not yet taken reaches min_iou;
// - otherwise it is a false positive when it reaches min_iou with an already
//   taken robot box (a second detection) or with a `fallen` box (the detector
//   must not fire on fallen robots, docs/detector.md);
// - otherwise it is ignored (neither true nor false positive) when it touches
//   an `ignore` box (detect::overlaps_ignore: either box holds the other's
//   centre), else a false positive;
// - robots are `robot` boxes; `fallen` and `ignore` boxes are never robots.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core/types.hpp>

#include "twinsight/core/observation.hpp"
#include "twinsight/detect/labels.hpp"

namespace twinsight::eval {

enum class PhotoDetection : std::uint8_t { kTruePositive, kFalsePositive, kIgnored };

struct PhotoMatch {
  std::vector<PhotoDetection> det_class;  ///< Per detection (input order).
  std::vector<int> det_of_label;          ///< Per label: the true positive on it, or -1.
  int robots = 0, detected = 0, false_positives = 0, ignored = 0;
  int on_fallen = 0;                      ///< False positives on a fallen box.
};

/// Classifies one photo's detections against its labels (rule above).
PhotoMatch match_photo(const std::vector<detect::LabeledBox>& labels,
                       const std::vector<Observation>& detections, double min_iou = 0.5);

/// A scored, not ignored detection, for the precision-recall curve.
struct RankedDetection {
  float score = 0.0F;
  bool true_positive = false;
};

/// Area under the precision-recall curve with precision made monotone (VOC 2010+,
/// all points) of `ranked` (any order) against `positives` robots; 0 when there are none.
double average_precision(std::vector<RankedDetection> ranked, int positives);

/// Robot box height bands of the per-height recall, px: [edge_i, edge_i+1).
constexpr std::array<double, 5> kHeightBandEdgesPx{0.0, 24.0, 40.0, 80.0, 1e9};
constexpr std::size_t kHeightBands = kHeightBandEdgesPx.size() - 1;
/// The band of a box height (the last band for anything at or above its lower edge).
std::size_t height_band(double box_h_px);

/// Every photo's match, summed. Plain data.
struct PhotoScore {
  int photos = 0, robots = 0, detected = 0, false_positives = 0, ignored = 0, on_fallen = 0;
  std::array<int, kHeightBands> band_robots{};
  std::array<int, kHeightBands> band_detected{};
  std::vector<RankedDetection> ranked;

  /// Adds one photo: `m` = match_photo(labels, detections).
  void add(const std::vector<detect::LabeledBox>& labels, const std::vector<Observation>& detections,
           const PhotoMatch& m);
  [[nodiscard]] double recall() const;
  [[nodiscard]] double precision() const;
  [[nodiscard]] double ap() const { return average_precision(ranked, robots); }
};

}  // namespace twinsight::eval
