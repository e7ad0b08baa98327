// The labelled-photo scorer: true/false/ignored detections, ignore boxes,
// duplicates, fallen robots, AP and the height bands.
#include <gtest/gtest.h>

#include "twinsight/eval/photo_score.hpp"

namespace twinsight::eval {
namespace {

using detect::BoxLabel;
using detect::LabeledBox;

LabeledBox label(float x, float y, float w, float h, BoxLabel l = BoxLabel::kRobot) {
  LabeledBox b;
  b.box = cv::Rect2f(x, y, w, h);
  b.label = l;
  return b;
}

Observation det(float x, float y, float w, float h, float score) {
  Observation o;
  o.box = cv::Rect2f(x, y, w, h);
  o.score = score;
  return o;
}

TEST(PhotoScore, HitsMissesAndFalsePositives) {
  const std::vector<LabeledBox> labels{label(10, 10, 20, 40), label(100, 10, 20, 40)};
  const std::vector<Observation> dets{det(11, 11, 20, 40, 3.0F), det(200, 200, 20, 40, 2.0F)};
  const PhotoMatch m = match_photo(labels, dets);
  EXPECT_EQ(m.robots, 2);
  EXPECT_EQ(m.detected, 1);
  EXPECT_EQ(m.false_positives, 1);
  EXPECT_EQ(m.det_class[0], PhotoDetection::kTruePositive);
  EXPECT_EQ(m.det_class[1], PhotoDetection::kFalsePositive);
  EXPECT_EQ(m.det_of_label[0], 0);
  EXPECT_EQ(m.det_of_label[1], -1);
}

TEST(PhotoScore, ADetectionTouchingAnIgnoreBoxIsNeitherTrueNorFalse) {
  // A person half in view marked ignore; a detection on it, one inside it (small, low IoU).
  const std::vector<LabeledBox> labels{label(0, 0, 40, 100, BoxLabel::kIgnore)};
  const std::vector<Observation> dets{det(2, 2, 36, 95, 3.0F), det(10, 30, 10, 25, 2.0F),
                                      det(300, 0, 40, 100, 1.0F)};
  const PhotoMatch m = match_photo(labels, dets);
  EXPECT_EQ(m.robots, 0);
  EXPECT_EQ(m.ignored, 2);
  EXPECT_EQ(m.false_positives, 1);
  EXPECT_EQ(m.det_class[0], PhotoDetection::kIgnored);
  EXPECT_EQ(m.det_class[1], PhotoDetection::kIgnored);
  EXPECT_EQ(m.det_class[2], PhotoDetection::kFalsePositive);
  PhotoScore s;
  s.add(labels, dets, m);
  EXPECT_EQ(s.ranked.size(), 1U);  // ignored detections leave the precision-recall curve alone
}

TEST(PhotoScore, SecondDetectionsAndDetectionsOfFallenRobotsAreFalsePositives) {
  const std::vector<LabeledBox> labels{label(10, 10, 20, 40), label(100, 50, 50, 20, BoxLabel::kFallen),
                                       label(0, 0, 200, 200, BoxLabel::kIgnore)};
  const std::vector<Observation> dets{det(10, 10, 20, 40, 2.0F), det(11, 10, 20, 40, 3.0F),
                                      det(100, 50, 48, 20, 1.0F)};
  const PhotoMatch m = match_photo(labels, dets);
  EXPECT_EQ(m.detected, 1);
  EXPECT_EQ(m.det_class[1], PhotoDetection::kTruePositive);  // the higher score takes the robot
  EXPECT_EQ(m.det_class[0], PhotoDetection::kFalsePositive);
  EXPECT_EQ(m.det_class[2], PhotoDetection::kFalsePositive);
  EXPECT_EQ(m.false_positives, 2);
  EXPECT_EQ(m.on_fallen, 1);
  EXPECT_EQ(m.ignored, 0);  // inside the ignore box, but a duplicate / a fallen robot
}

TEST(PhotoScore, AveragePrecisionIsTheAreaUnderTheMonotonePrecision) {
  // 2 robots; ranked hit, miss, hit: precision 1 at recall 0.5, 2/3 at recall 1.
  EXPECT_NEAR(average_precision({{0.9F, true}, {0.8F, false}, {0.7F, true}}, 2), 0.5 + 0.5 * 2.0 / 3.0,
              1e-12);
  // Any input order; a false positive ranked last costs nothing.
  EXPECT_NEAR(average_precision({{0.1F, false}, {0.7F, true}, {0.9F, true}}, 2), 1.0, 1e-12);
  EXPECT_NEAR(average_precision({{0.9F, true}}, 4), 0.25, 1e-12);
  EXPECT_EQ(average_precision({{0.9F, true}}, 0), 0.0);
  EXPECT_EQ(average_precision({}, 3), 0.0);
}

TEST(PhotoScore, RecallPerHeightBand) {
  EXPECT_EQ(height_band(10.0), 0U);
  EXPECT_EQ(height_band(24.0), 1U);
  EXPECT_EQ(height_band(39.9), 1U);
  EXPECT_EQ(height_band(40.0), 2U);
  EXPECT_EQ(height_band(500.0), 3U);
  const std::vector<LabeledBox> labels{label(0, 0, 12, 30), label(100, 0, 40, 100)};
  const std::vector<Observation> dets{det(100, 0, 40, 100, 1.0F)};
  PhotoScore s;
  s.add(labels, dets, match_photo(labels, dets));
  EXPECT_EQ(s.band_robots[1], 1);
  EXPECT_EQ(s.band_detected[1], 0);
  EXPECT_EQ(s.band_robots[3], 1);
  EXPECT_EQ(s.band_detected[3], 1);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.ap(), 0.5);
}

}  // namespace
}  // namespace twinsight::eval
