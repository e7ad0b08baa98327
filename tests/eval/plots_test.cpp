#include "twinsight/eval/plots.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <opencv2/imgcodecs.hpp>

#include "twinsight/core/angle.hpp"
#include "twinsight/eval/robot_frames_csv.hpp"
#include "twinsight/eval/scorer.hpp"

#include "eval/scorer_fixtures.hpp"

namespace twinsight::eval {
namespace {

using fixtures::detection;
using fixtures::robot;
using fixtures::tracklet;

// Frame with robots 1 (right), 2 (wrong label 1), 3 (detected, no label),
// 4 (visible, missed), 5 (not visible).
Scorer scored_frames(int frames) {
  Scorer sc;
  const cv::Rect2f a(100, 100, 50, 100), b(400, 100, 50, 100), c(700, 100, 50, 100),
      d(900, 100, 50, 100);
  const std::vector<dataset::RobotTruth> truth = {robot(1, a, 2.0), robot(2, b, 3.0),
                                                  robot(3, c, 4.0), robot(4, d, 5.0),
                                                  robot(5, {}, 7.0, 0.0)};
  pipeline::FrameOutput out;
  out.observations = {detection(a, {125, 200}, 1.1, 2.1), detection(b, {425, 210}, 2.0, 2.7),
                      detection(c, {725, 200}, 1.0, 4.0)};
  out.tracklets = {tracklet(10, out.observations[0]), tracklet(11, out.observations[1]),
                   tracklet(12, out.observations[2])};
  for (int f = 0; f < frames; ++f) sc.add_frame(f, truth, out, {{10, 1}, {11, 1}, {12, -1}});
  return sc;
}

int count_color(const cv::Mat& img, const cv::Scalar& c, int tol = 30) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const auto& p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol &&
          std::abs(p[2] - c[2]) <= tol)
        ++n;
    }
  }
  return n;
}

TEST(EvalPlots, ScorerRecordsEveryRobotOfEveryFrame) {
  const Scorer sc = scored_frames(2);
  const auto& rf = sc.table().robot_frames;
  ASSERT_EQ(rf.size(), 10U);
  EXPECT_EQ(rf[0].state, RobotFrameState::kRight);
  EXPECT_EQ(rf[1].state, RobotFrameState::kWrong);
  EXPECT_EQ(rf[1].label, 1);
  EXPECT_EQ(rf[2].state, RobotFrameState::kUnlabelled);
  EXPECT_EQ(rf[3].state, RobotFrameState::kMissed);
  EXPECT_EQ(rf[4].state, RobotFrameState::kNotVisible);
  EXPECT_EQ(rf[9].frame, 1);
  EXPECT_NEAR(rad_to_deg(rf[0].heading_error_rad), rad_to_deg(0.1), 1e-9);
  EXPECT_NEAR(rf[1].foot_error_px, 10.0, 1e-6);
  EXPECT_NEAR(rf[1].ground_error_m, 0.3, 1e-9);
  EXPECT_DOUBLE_EQ(rf[3].distance_m, 5.0);
  EXPECT_TRUE(std::isnan(rf[3].heading_error_rad));
  EXPECT_TRUE(std::isnan(rf[4].foot_error_px));
  // The metrics are those of the same frames without the records.
  EXPECT_EQ(sc.table().eligible, 8);
  EXPECT_EQ(sc.table().detected, 6);
  EXPECT_EQ(sc.table().id_frames, 2);
  EXPECT_EQ(sc.table().id_frames_right, 0);
}

// A partly visible robot that no detection found is "not counted", not "missed"
// (the bar counts only >= 50 % visible robots), so the timeline does not call
// it a miss.
TEST(EvalPlots, PartlyVisibleUndetectedRobotIsNotCountedNotMissed) {
  Scorer sc;
  const cv::Rect2f a(100, 100, 50, 100), b(400, 100, 50, 100), c(700, 100, 50, 100);
  const std::vector<dataset::RobotTruth> truth = {robot(1, a, 2.0, 0.3), robot(2, b, 3.0),
                                                  robot(3, c, 8.0)};
  pipeline::FrameOutput out;
  sc.add_frame(0, truth, out, {});
  const auto& rf = sc.table().robot_frames;
  ASSERT_EQ(rf.size(), 3U);
  EXPECT_EQ(rf[0].state, RobotFrameState::kNotCounted);  // 30 % visible
  EXPECT_EQ(rf[1].state, RobotFrameState::kMissed);      // eligible
  EXPECT_EQ(rf[2].state, RobotFrameState::kNotCounted);  // 8 m away
  EXPECT_DOUBLE_EQ(rf[0].visible_fraction, 0.3);
}

TEST(EvalPlots, RobotFramesCsvHasOneRowPerRobotFrameWithTheMatchedDetection) {
  const Scorer sc = scored_frames(1);
  std::ostringstream os;
  write_robot_frames_csv(sc.table(), os);
  std::vector<std::string> lines;
  std::istringstream is(os.str());
  for (std::string l; std::getline(is, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 6U);  // header + 5 robots
  EXPECT_EQ(lines[0].rfind("frame,robot_id,state,label,", 0), 0U);
  // Robot 2: wrong label 1, foot (425, 210) vs truth (425, 200): 10 px.
  EXPECT_EQ(lines[2],
            "0,2,wrong,1,3,1,0,425,200,400,100,50,100,425,210,segmented,10,57.2958,114.592,"
            "57.2958,0.3,1");
  // Robot 4: missed: no detection fields.
  EXPECT_EQ(lines[4], "0,4,missed,-1,5,1,0,925,200,,,,,,,not_computed,,57.2958,,,,1");
  const std::string bad = "/nonexistent_dir_twinsight/robot_frames.csv";
  const Status st = write_robot_frames_csv(sc.table(), bad);
  EXPECT_EQ(st.code, StatusCode::kIoError);
  EXPECT_NE(st.message.find(bad), std::string::npos);
}

TEST(EvalPlots, BinnedMedianSkipsNanAndSparseBins) {
  std::vector<double> centres, medians;
  binned_median({0.1, 0.2, 0.3, 0.4, 1.2, 1.3, NAN}, {1, 5, 3, NAN, 9, 9, 4}, 0.5, 2, centres,
                medians);
  ASSERT_EQ(centres.size(), 2U);
  EXPECT_DOUBLE_EQ(centres[0], 0.25);
  EXPECT_DOUBLE_EQ(medians[0], 3.0);
  EXPECT_DOUBLE_EQ(centres[1], 1.25);
  EXPECT_DOUBLE_EQ(medians[1], 9.0);
}

TEST(EvalPlots, TimelineShowsRightWrongNoneMissedAndUnseen) {
  const Scorer sc = scored_frames(50);
  const cv::Mat img = render_identity_timeline(sc.table(), "t");
  EXPECT_EQ(img.cols, 900);
  EXPECT_EQ(img.rows, 120 + 56 * 5);
  for (const cv::Scalar& c : {cv::Scalar(115, 158, 0), cv::Scalar(0, 94, 213),
                              cv::Scalar(0, 159, 230), cv::Scalar(160, 160, 160)}) {
    EXPECT_GT(count_color(img, c, 10), 5000) << c;  // a whole row each, legend aside
  }
}

TEST(EvalPlots, ErrorVsDistanceHasThreePanelsAndEmptyDataRenders) {
  const Scorer sc = scored_frames(5);
  const cv::Mat img = render_error_vs_distance(sc.table(), "t");
  EXPECT_EQ(img.size(), cv::Size(900, 900));
  EXPECT_GT(count_color(img, cv::Scalar(0, 94, 213), 20), 100);  // binned medians
  const cv::Mat empty = render_error_vs_distance(Table1{}, "empty");
  EXPECT_EQ(empty.size(), cv::Size(900, 900));
  EXPECT_EQ(render_ms_per_frame({}, "empty").size(), cv::Size(900, 500));
}

TEST(EvalPlots, WritesThePngsAndSkipsMsPerFrameWithoutTimes) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("twinsight_eval_plots_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RunResult r;
  r.table = scored_frames(3).table();
  std::vector<std::string> written;
  ASSERT_TRUE(write_eval_plots(r, "seq", (dir / "a").string(), written).is_ok());
  EXPECT_EQ(written.size(), 2U);
  EXPECT_FALSE(std::filesystem::exists(dir / "a" / "ms_per_frame.png"));
  r.frame_ms = {5.0, 6.0, 5.5};
  written.clear();
  ASSERT_TRUE(write_eval_plots(r, "seq", (dir / "b").string(), written).is_ok());
  ASSERT_EQ(written.size(), 3U);
  for (const auto& p : written) EXPECT_FALSE(cv::imread(p).empty()) << p;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace twinsight::eval
