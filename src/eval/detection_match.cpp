#include "twinsight/eval/detection_match.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "twinsight/detect/cascade.hpp"
#include "twinsight/track/assignment.hpp"

namespace twinsight::eval {

using detect::box_iou;

namespace {

// Classifies each truth robot; returns the upright ones (truth indices) to match.
std::vector<int> classify_truth(const std::vector<dataset::RobotTruth>& truth,
                                const MatchOptions& opt, FrameMatch& m) {
  std::vector<int> upright;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const dataset::RobotTruth& g = truth[i];
    if (g.visible_fraction <= 0.0 || g.box.area() <= 0.0F) continue;
    const bool visible_enough = g.visible_fraction >= opt.min_visible_fraction;
    if (g.fallen) {
      m.truth_class[i] = visible_enough ? TruthClass::kFallen : TruthClass::kFallenHidden;
      continue;
    }
    const double dist = std::hypot(g.ground_xy_m.x, g.ground_xy_m.y);
    const bool eligible = visible_enough && dist >= opt.min_distance_m && dist <= opt.max_distance_m;
    m.truth_class[i] = eligible ? TruthClass::kEligible : TruthClass::kNotEligible;
    m.eligible += eligible ? 1 : 0;
    upright.push_back(static_cast<int>(i));
  }
  return upright;
}

// One-to-one matching of upright robots and detections, IoU >= min_iou.
void match_upright(const std::vector<dataset::RobotTruth>& truth,
                   const std::vector<cv::Rect2f>& boxes, const std::vector<int>& upright,
                   const MatchOptions& opt, FrameMatch& m) {
  const std::size_t nd = boxes.size();
  if (upright.empty() || nd == 0) return;
  constexpr double kForbidden = 10.0;
  Eigen::MatrixXd cost(static_cast<long>(upright.size()), static_cast<long>(nd));
  for (std::size_t r = 0; r < upright.size(); ++r) {
    for (std::size_t j = 0; j < nd; ++j) {
      const double o = box_iou(truth[static_cast<std::size_t>(upright[r])].box, boxes[j]);
      cost(static_cast<long>(r), static_cast<long>(j)) = o >= opt.min_iou ? 1.0 - o : kForbidden;
    }
  }
  const std::vector<int> a = track::solve_assignment(cost);
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (a[r] < 0 || cost(static_cast<long>(r), a[r]) >= kForbidden) continue;
    const auto i = static_cast<std::size_t>(upright[r]);
    m.det_of_truth[i] = a[r];
    m.truth_of_det[static_cast<std::size_t>(a[r])] = static_cast<int>(i);
  }
}

// Whether detection j (no true positive) is of a robot no true positive took: matched to a
// non-eligible one, or overlapping one enough (IoU or amodal cover).
bool of_untaken_robot(const std::vector<dataset::RobotTruth>& truth,
                      const std::vector<cv::Rect2f>& boxes, std::size_t j, const MatchOptions& opt,
                      const FrameMatch& m) {
  bool of_robot = m.truth_of_det[j] >= 0;  // matched to a non-eligible robot
  const float area = boxes[j].area();
  for (std::size_t i = 0; i < truth.size() && !of_robot; ++i) {
    const TruthClass c = m.truth_class[i];
    if (c == TruthClass::kInvisible) continue;
    const int d = m.det_of_truth[i];
    if (d >= 0 && m.det_class[static_cast<std::size_t>(d)] == DetectionClass::kTruePositive) {
      continue;
    }
    const cv::Rect2f& g = truth[i].box;
    const double inter = (g & boxes[j]).area();
    const double v = std::min(1.0, truth[i].visible_fraction);
    const bool amodal = inter >= opt.ignore_min_cover * g.area() &&
                        inter >= opt.ignore_min_cover * v * area;
    of_robot = box_iou(g, boxes[j]) >= opt.ignore_min_iou || amodal;
  }
  return of_robot;
}

}  // namespace

FrameMatch match_detections(const std::vector<dataset::RobotTruth>& truth,
                            const std::vector<cv::Rect2f>& boxes, const MatchOptions& opt) {
  FrameMatch m;
  const std::size_t nt = truth.size();
  const std::size_t nd = boxes.size();
  m.truth_class.assign(nt, TruthClass::kInvisible);
  m.det_of_truth.assign(nt, -1);
  m.truth_of_det.assign(nd, -1);
  m.det_class.assign(nd, DetectionClass::kFalsePositive);
  m.fallen_hit.assign(nt, 0);
  match_upright(truth, boxes, classify_truth(truth, opt, m), opt, m);
  for (std::size_t j = 0; j < nd; ++j) {
    const int i = m.truth_of_det[j];
    if (i >= 0 && m.truth_class[static_cast<std::size_t>(i)] == TruthClass::kEligible) {
      m.det_class[j] = DetectionClass::kTruePositive;
      ++m.detected;
    }
  }
  // Robots no true positive took absorb the detections that are of them.
  for (std::size_t j = 0; j < nd; ++j) {
    if (m.det_class[j] == DetectionClass::kTruePositive) continue;
    ++m.false_positives_strict;
    if (of_untaken_robot(truth, boxes, j, opt, m)) {
      m.det_class[j] = DetectionClass::kIgnored;
      ++m.ignored;
    } else {
      ++m.false_positives;
    }
  }
  for (std::size_t i = 0; i < nt; ++i) {
    if (m.truth_class[i] != TruthClass::kFallen) continue;
    ++m.fallen;
    for (std::size_t j = 0; j < nd && m.fallen_hit[i] == 0; ++j) {
      if (box_iou(truth[i].box, boxes[j]) >= opt.fallen_min_iou) m.fallen_hit[i] = 1;
    }
    m.fallen_detected += m.fallen_hit[i];
  }
  return m;
}

}  // namespace twinsight::eval
