#include "twinsight/eval/photo_score.hpp"

#include <algorithm>
#include <numeric>

#include "twinsight/detect/cascade.hpp"

namespace twinsight::eval {
namespace {

using detect::BoxLabel;

// Detection indices by descending score, ties top-left first: a deterministic order.
std::vector<int> by_score(const std::vector<Observation>& d) {
  std::vector<int> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (d[a].score != d[b].score) return d[a].score > d[b].score;
    if (d[a].box.y != d[b].box.y) return d[a].box.y < d[b].box.y;
    return d[a].box.x < d[b].box.x;
  });
  return order;
}

// The label of `kind` with the highest IoU with `box` (taken ones skipped when `taken` is
// given), or -1 below min_iou.
int best_label(const std::vector<detect::LabeledBox>& labels, BoxLabel kind, const cv::Rect2f& box,
               double min_iou, const std::vector<int>* taken) {
  int best = -1;
  float best_iou = 0.0F;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].label != kind || (taken != nullptr && (*taken)[i] >= 0)) continue;
    const float iou = detect::box_iou(box, labels[i].box);
    if (iou >= min_iou && iou > best_iou) {
      best = static_cast<int>(i);
      best_iou = iou;
    }
  }
  return best;
}

bool touches_ignore(const std::vector<detect::LabeledBox>& labels, const cv::Rect2f& box) {
  return std::any_of(labels.begin(), labels.end(), [&](const detect::LabeledBox& l) {
    return l.label == BoxLabel::kIgnore && detect::overlaps_ignore(box, l.box);
  });
}

}  // namespace

PhotoMatch match_photo(const std::vector<detect::LabeledBox>& labels,
                       const std::vector<Observation>& detections, double min_iou) {
  PhotoMatch m;
  m.det_class.assign(detections.size(), PhotoDetection::kFalsePositive);
  m.det_of_label.assign(labels.size(), -1);
  for (const detect::LabeledBox& l : labels) m.robots += l.label == BoxLabel::kRobot ? 1 : 0;
  for (const int j : by_score(detections)) {
    const cv::Rect2f& box = detections[j].box;
    if (const int i = best_label(labels, BoxLabel::kRobot, box, min_iou, &m.det_of_label); i >= 0) {
      m.det_of_label[i] = j;
      m.det_class[j] = PhotoDetection::kTruePositive;
      ++m.detected;
      continue;
    }
    const bool duplicate = best_label(labels, BoxLabel::kRobot, box, min_iou, nullptr) >= 0;
    const bool fallen = best_label(labels, BoxLabel::kFallen, box, min_iou, nullptr) >= 0;
    if (!duplicate && !fallen && touches_ignore(labels, box)) {
      m.det_class[j] = PhotoDetection::kIgnored;
      ++m.ignored;
      continue;
    }
    ++m.false_positives;
    m.on_fallen += fallen && !duplicate ? 1 : 0;
  }
  return m;
}

double average_precision(std::vector<RankedDetection> ranked, int positives) {
  if (positives <= 0) return 0.0;
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const RankedDetection& a, const RankedDetection& b) { return a.score > b.score; });
  std::vector<double> recall, precision;
  int tp = 0;
  for (std::size_t k = 0; k < ranked.size(); ++k) {
    tp += ranked[k].true_positive ? 1 : 0;
    recall.push_back(static_cast<double>(tp) / positives);
    precision.push_back(static_cast<double>(tp) / static_cast<double>(k + 1));
  }
  for (std::size_t k = precision.size(); k-- > 1;) {
    precision[k - 1] = std::max(precision[k - 1], precision[k]);
  }
  double ap = 0.0;
  double prev_recall = 0.0;
  for (std::size_t k = 0; k < recall.size(); ++k) {
    ap += (recall[k] - prev_recall) * precision[k];
    prev_recall = recall[k];
  }
  return ap;
}

std::size_t height_band(double box_h_px) {
  for (std::size_t b = kHeightBands; b-- > 1;) {
    if (box_h_px >= kHeightBandEdgesPx[b]) return b;
  }
  return 0;
}

void PhotoScore::add(const std::vector<detect::LabeledBox>& labels,
                     const std::vector<Observation>& detections, const PhotoMatch& m) {
  ++photos;
  robots += m.robots;
  detected += m.detected;
  false_positives += m.false_positives;
  ignored += m.ignored;
  on_fallen += m.on_fallen;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].label != BoxLabel::kRobot) continue;
    const std::size_t b = height_band(labels[i].box.height);
    ++band_robots[b];
    band_detected[b] += m.det_of_label[i] >= 0 ? 1 : 0;
  }
  for (std::size_t j = 0; j < detections.size(); ++j) {
    if (m.det_class[j] == PhotoDetection::kIgnored) continue;
    ranked.push_back({detections[j].score, m.det_class[j] == PhotoDetection::kTruePositive});
  }
}

double PhotoScore::recall() const {
  return robots > 0 ? static_cast<double>(detected) / robots : 0.0;
}

double PhotoScore::precision() const {
  const int n = detected + false_positives;
  return n > 0 ? static_cast<double>(detected) / n : 0.0;
}

}  // namespace twinsight::eval
