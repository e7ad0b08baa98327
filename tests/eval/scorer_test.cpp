#include "twinsight/eval/scorer.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eval/scorer_fixtures.hpp"

namespace twinsight::eval {
namespace {

using fixtures::detection;
using fixtures::robot;
using fixtures::tracklet;

TEST(Scorer, CountsDetectionsFalsePositivesFootHeadingAndLabels) {
  Scorer sc;
  const cv::Rect2f a(100, 100, 50, 100), b(400, 100, 50, 100), fp(800, 100, 50, 100);
  const std::vector<dataset::RobotTruth> truth = {robot(1, a, 2.0), robot(2, b, 3.0),
                                                  robot(3, {0, 0, 10, 10}, 8.0)};
  pipeline::FrameOutput out;
  out.observations = {detection(a, {125, 200}, 1.1),             // foot ok, heading ok
                      detection({402, 100, 50, 100}, {425, 215}, 2.0),  // foot off, heading off
                      detection(fp, {0, 0}, 0.0)};
  out.tracklets = {tracklet(10, out.observations[0]), tracklet(11, out.observations[1])};
  sc.add_frame(0, truth, out, {{10, 1}, {11, 1}});  // robot 2 wrongly labelled 1
  const Table1& t = sc.table();
  EXPECT_EQ(t.eligible, 2);  // robot 3 is 8 m away
  EXPECT_EQ(t.detected, 2);
  EXPECT_EQ(t.false_positives, 1);
  EXPECT_EQ(t.foot_total, 2);
  EXPECT_EQ(t.foot_ok, 1);
  EXPECT_EQ(t.heading_total, 2);
  EXPECT_EQ(t.heading_ok, 1);
  EXPECT_EQ(t.id_frames, 1);
  EXPECT_EQ(t.id_frames_right, 0);

  // Next frame: labels right; robot 2's label changed 1 -> 2: one switch.
  sc.add_frame(1, truth, out, {{10, 1}, {11, 2}});
  EXPECT_EQ(sc.table().id_frames_right, 1);
  EXPECT_EQ(sc.table().total_id_switches(), 1);
  EXPECT_EQ(sc.mot_gt().size(), 4U);
  EXPECT_EQ(sc.mot_result().size(), 4U);
}

TEST(Scorer, FallenAndPartlyVisibleRobotsAreNotEligible) {
  Scorer sc;
  auto fallen = robot(1, {100, 100, 80, 40}, 2.0);
  fallen.fallen = true;
  const auto hidden = robot(2, {300, 100, 50, 100}, 2.0, 0.3);
  pipeline::FrameOutput out;
  out.observations = {detection({100, 100, 80, 40}, {140, 140}, 0.0),
                      detection({300, 100, 50, 100}, {325, 200}, 0.0)};
  sc.add_frame(0, {fallen, hidden}, out, {});
  EXPECT_EQ(sc.table().eligible, 0);
  EXPECT_EQ(sc.table().fallen_frames, 1);
  EXPECT_EQ(sc.table().fallen_detected, 1);
  EXPECT_EQ(sc.table().false_positives, 0);  // both are detections of a real robot
  EXPECT_EQ(sc.table().false_positives_strict, 2);
  EXPECT_EQ(sc.table().ignored_detections, 2);
}

TEST(Scorer, ReportsStrictAndRuleFalsePositivesInMarkdownAndJson) {
  Scorer sc;
  const auto far = robot(1, {100, 100, 20, 40}, 8.0);  // too far: not eligible
  pipeline::FrameOutput out;
  out.observations = {detection({100, 100, 20, 40}, {110, 140}, 0.0),
                      detection({600, 300, 40, 80}, {620, 380}, 0.0)};  // on no robot
  sc.add_frame(0, {far}, out, {});
  sc.add_frame(1, {far}, out, {});
  const Table1& t = sc.table();
  EXPECT_EQ(t.false_positives, 2);
  EXPECT_EQ(t.false_positives_strict, 4);
  EXPECT_EQ(t.ignored_detections, 2);
  EXPECT_DOUBLE_EQ(t.fp_per_1000_frames(), 1000.0);
  EXPECT_DOUBLE_EQ(t.fp_strict_per_1000_frames(), 2000.0);
  const metrics::SequenceReport mot;
  EXPECT_NE(format_markdown(t, mot).find("| false positives per 1000 frames, strict | 2000.0 |"),
            std::string::npos);
  const auto json = nlohmann::json::parse(format_json(t, mot));
  EXPECT_EQ(json["false_positives_strict"], 4);
  EXPECT_EQ(json["false_positives"], 2);
  EXPECT_EQ(json["fp_strict_per_1000_frames"], 2000.0);
}

}  // namespace
}  // namespace twinsight::eval
