#include "twinsight/eval/detection_match.hpp"

#include <gtest/gtest.h>

namespace twinsight::eval {
namespace {

dataset::RobotTruth robot(cv::Rect2f box, double dist_m, double vis = 1.0, bool fallen = false) {
  dataset::RobotTruth r;
  r.box = box;
  r.visible_fraction = vis;
  r.ground_xy_m = {dist_m, 0.0};
  r.fallen = fallen;
  return r;
}

TEST(DetectionMatch, EligibleRobotMatchedAtIouHalfIsATruePositive) {
  const cv::Rect2f a(100, 100, 50, 100);
  const FrameMatch m = match_detections({robot(a, 2.0)}, {a, {400, 100, 50, 100}});
  EXPECT_EQ(m.eligible, 1);
  EXPECT_EQ(m.detected, 1);
  EXPECT_EQ(m.det_of_truth[0], 0);
  EXPECT_EQ(m.det_class[0], DetectionClass::kTruePositive);
  EXPECT_EQ(m.det_class[1], DetectionClass::kFalsePositive);  // on no robot
  EXPECT_EQ(m.false_positives, 1);
  EXPECT_EQ(m.false_positives_strict, 1);
  EXPECT_EQ(m.ignored, 0);
}

TEST(DetectionMatch, DetectionsOfNonEligibleRobotsAreIgnoredNotFalsePositives) {
  const cv::Rect2f far_box(100, 100, 20, 40), near_box(300, 50, 200, 400);
  const cv::Rect2f hidden_box(600, 100, 50, 100);
  const std::vector<dataset::RobotTruth> truth = {robot(far_box, 7.0), robot(near_box, 0.6),
                                                  robot(hidden_box, 3.0, 0.3)};
  const FrameMatch m = match_detections(truth, {far_box, near_box, hidden_box});
  EXPECT_EQ(m.eligible, 0);
  EXPECT_EQ(m.truth_class[0], TruthClass::kNotEligible);
  EXPECT_EQ(m.detected, 0);
  EXPECT_EQ(m.false_positives_strict, 3);
  EXPECT_EQ(m.false_positives, 0);
  EXPECT_EQ(m.ignored, 3);
}

TEST(DetectionMatch, FullBodyBoxOfAPartlyOccludedRobotIsIgnoredAndTheRobotMissed) {
  // 55 % visible: only the left part shows; the detection is the whole body (IoU 0.4).
  const cv::Rect2f visible(100, 100, 20, 100), full(100, 100, 50, 100);
  FrameMatch m = match_detections({robot(visible, 3.0, 0.55)}, {full});
  EXPECT_EQ(m.eligible, 1);
  EXPECT_EQ(m.detected, 0);         // the robot is missed (IoU < 0.5 with what is visible) ...
  EXPECT_EQ(m.false_positives, 0);  // ... but its detection is no false positive
  EXPECT_EQ(m.ignored, 1);
  // 25 % visible (not eligible), the same boxes: still its full body.
  m = match_detections({robot({100, 100, 20, 50}, 3.0, 0.25)}, {full});
  EXPECT_EQ(m.eligible, 0);
  EXPECT_EQ(m.false_positives, 0);
  // A box eight times the robot's estimated full size around it is not a detection of it.
  m = match_detections({robot(visible, 3.0, 0.55)}, {{50, 50, 150, 200}});
  EXPECT_EQ(m.false_positives, 1);
  // Nor is a box holding less than half of what is visible.
  m = match_detections({robot(full, 3.0, 1.0)}, {{100, 100, 50, 25}});
  EXPECT_EQ(m.false_positives, 1);
}

TEST(DetectionMatch, MislocalisedDetectionOfAMissedRobotCountsOnlyAsTheMiss) {
  const cv::Rect2f wide(175, 192, 142, 250), shifted(154, 196, 96, 229);  // IoU 0.43
  FrameMatch m = match_detections({robot(wide, 2.6)}, {shifted});
  EXPECT_EQ(m.detected, 0);
  EXPECT_EQ(m.false_positives, 0);
  EXPECT_EQ(m.false_positives_strict, 1);
  // With IoU under ignore_min_iou (0.3) it is a false positive as well.
  m = match_detections({robot(wide, 2.6)}, {{100, 196, 96, 229}});  // IoU 0.09
  EXPECT_EQ(m.false_positives, 1);
}

TEST(DetectionMatch, SecondDetectionOfAFoundRobotIsAFalsePositive) {
  const cv::Rect2f a(100, 100, 50, 100);
  const FrameMatch m = match_detections({robot(a, 2.0)}, {a, {102, 100, 50, 100}});
  EXPECT_EQ(m.detected, 1);
  EXPECT_EQ(m.false_positives, 1);
  EXPECT_EQ(m.ignored, 0);
}

TEST(DetectionMatch, HungarianPrefersTheOneToOneAssignment) {
  // Detection 0 overlaps both robots; greedy on robot 0 would take it and leave robot 1 unmatched.
  const cv::Rect2f r0(100, 100, 50, 100), r1(120, 100, 50, 100);
  const cv::Rect2f d0(108, 100, 50, 100), d1(84, 100, 50, 100);
  const FrameMatch m = match_detections({robot(r0, 2.0), robot(r1, 2.0)}, {d0, d1});
  EXPECT_EQ(m.detected, 2);
  EXPECT_EQ(m.det_of_truth[0], 1);
  EXPECT_EQ(m.det_of_truth[1], 0);
}

TEST(DetectionMatch, FallenRobotsCountWhenADetectionOverlapsThemAtIouPointThree) {
  const cv::Rect2f lying(100, 300, 120, 50);
  const std::vector<dataset::RobotTruth> truth = {robot(lying, 2.0, 1.0, true),
                                                  robot({400, 300, 120, 50}, 2.0, 1.0, true),
                                                  robot({700, 300, 120, 50}, 2.0, 0.3, true)};
  const FrameMatch m = match_detections(truth, {{100, 290, 60, 70}, {700, 300, 120, 50}});
  EXPECT_EQ(m.truth_class[0], TruthClass::kFallen);
  EXPECT_EQ(m.truth_class[2], TruthClass::kFallenHidden);
  EXPECT_EQ(m.eligible, 0);
  EXPECT_EQ(m.fallen, 2);  // the 30 % visible one is not counted
  EXPECT_EQ(m.fallen_detected, 1);
  EXPECT_EQ(m.fallen_hit[0], 1);
  EXPECT_EQ(m.fallen_hit[1], 0);
  // Both detections are of a fallen robot: ignored, not false positives.
  EXPECT_EQ(m.false_positives, 0);
  EXPECT_EQ(m.false_positives_strict, 2);
}

TEST(DetectionMatch, InvisibleRobotsAbsorbNothing) {
  auto gone = robot({100, 100, 50, 100}, 2.0, 0.0);
  const FrameMatch m = match_detections({gone}, {{100, 100, 50, 100}});
  EXPECT_EQ(m.truth_class[0], TruthClass::kInvisible);
  EXPECT_EQ(m.false_positives, 1);
  const FrameMatch none = match_detections({}, {});
  EXPECT_EQ(none.false_positives_strict, 0);
}

}  // namespace
}  // namespace twinsight::eval
