#include "twinsight/team/marker.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace twinsight::team {
namespace {

constexpr double kFieldHueDeg = 120.0;  // BGR (40, 160, 40)

/// A green field with a white "robot" box at (100, 50) 60x160; `marker_bgr` painted on
/// its upper arms (rows 35-60 % of the box, the outer 12 px each side).
cv::Mat robot_image(const cv::Scalar& marker_bgr, bool with_marker) {
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(40, 160, 40));
  cv::rectangle(img, cv::Rect(100, 50, 60, 160), cv::Scalar(235, 235, 235), cv::FILLED);
  if (with_marker) {
    cv::rectangle(img, cv::Rect(100, 50 + 30, 12, 40), marker_bgr, cv::FILLED);
    cv::rectangle(img, cv::Rect(148, 50 + 30, 12, 40), marker_bgr, cv::FILLED);
  }
  return img;
}

config::Map map_of(const std::string& yaml) { return config::Map::load_string(yaml, "team.yaml"); }

TeamConfig enabled() {
  TeamConfig c;
  c.enabled = true;
  return c;
}

const cv::Rect2f kBox(100.F, 50.F, 60.F, 160.F);

TEST(ReadMarker, RedUpperArmsAreMarkedPlainWhiteIsNot) {
  const MarkerReading red =
      read_marker(robot_image({30, 30, 210}, true), kBox, kFieldHueDeg, enabled());
  EXPECT_EQ(red.status, MarkerStatus::kMarked);
  EXPECT_GT(red.marker_fraction, 0.2);
  const MarkerReading plain =
      read_marker(robot_image({30, 30, 210}, false), kBox, kFieldHueDeg, enabled());
  EXPECT_EQ(plain.status, MarkerStatus::kPlain);
  EXPECT_DOUBLE_EQ(plain.marker_fraction, 0.0);
}

TEST(ReadMarker, GrassInTheBandIsNotAMarker) {
  // The band's side margins are grass (a narrow robot in a wide box).
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(40, 160, 40));
  cv::rectangle(img, cv::Rect(120, 50, 20, 160), cv::Scalar(235, 235, 235), cv::FILLED);
  EXPECT_EQ(read_marker(img, kBox, kFieldHueDeg, enabled()).status, MarkerStatus::kPlain);
}

TEST(ReadMarker, OurOwnMarkerColourIsPlain) {
  TeamConfig c = enabled();
  c.own_marker_hue_deg = 0.0;  // we wear red
  const cv::Mat ours = robot_image({30, 30, 210}, true);
  EXPECT_EQ(read_marker(ours, kBox, kFieldHueDeg, c).status, MarkerStatus::kPlain);
  const cv::Mat blue = robot_image({210, 60, 30}, true);
  EXPECT_EQ(read_marker(blue, kBox, kFieldHueDeg, c).status, MarkerStatus::kMarked);
}

TEST(ReadMarker, BandCutByTheImageOrTooSmallIsNotJudged) {
  const cv::Mat img = robot_image({30, 30, 210}, true);
  EXPECT_EQ(read_marker(img, cv::Rect2f(-30.F, 50.F, 60.F, 160.F), kFieldHueDeg, enabled()).status,
            MarkerStatus::kUnjudged);
  EXPECT_EQ(read_marker(img, cv::Rect2f(100.F, 50.F, 4.F, 10.F), kFieldHueDeg, enabled()).status,
            MarkerStatus::kUnjudged);
}

TEST(IsMarkerHue, CircularDistancesToFieldAndOwnHue) {
  TeamConfig c = enabled();
  EXPECT_FALSE(is_marker_hue(150.0, 120.0, c)) << "30 deg from the field green";
  EXPECT_TRUE(is_marker_hue(170.0, 120.0, c));
  EXPECT_TRUE(is_marker_hue(350.0, 120.0, c));
  c.own_marker_hue_deg = 10.0;
  EXPECT_FALSE(is_marker_hue(350.0, 120.0, c)) << "20 deg from our hue across 0";
  EXPECT_TRUE(is_marker_hue(300.0, 120.0, c));
}

TEST(TeamEvidence, RunningMeanThenWindowAndVerdicts) {
  TeamConfig c = enabled();
  c.min_views = 4;
  c.window_views = 10;
  TeamEvidence e;
  for (int i = 0; i < 3; ++i) add_view(e, MarkerStatus::kMarked, c);
  EXPECT_EQ(judge_team(e, c), TeamVerdict::kUnknown) << "3 views < min_views";
  add_view(e, MarkerStatus::kUnjudged, c);
  add_view(e, MarkerStatus::kNotMeasured, c);
  EXPECT_EQ(e.judged_views, 3) << "only marked and plain views count";
  add_view(e, MarkerStatus::kPlain, c);
  EXPECT_DOUBLE_EQ(e.marked_share, 0.75);
  EXPECT_EQ(judge_team(e, c), TeamVerdict::kOpponent);
  for (int i = 0; i < 40; ++i) add_view(e, MarkerStatus::kPlain, c);
  EXPECT_EQ(e.judged_views, 10) << "capped at window_views";
  EXPECT_LT(e.marked_share, 0.25);
  EXPECT_EQ(judge_team(e, c), TeamVerdict::kOwn) << "a tracker swap is forgotten";
  c.enabled = false;
  EXPECT_EQ(judge_team(e, c), TeamVerdict::kUnknown);
}

TEST(TeamConfig, ParsesAndRejectsInvertedBandsAndShares) {
  const TeamConfig c = parse_team_config(map_of("enabled: true\nmin_views: 7\n"));
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.min_views, 7);
  EXPECT_THROW(parse_team_config(map_of("band_top_fraction: 0.5\nband_bottom_fraction: 0.4\n")),
               config::ConfigError);
  EXPECT_THROW(parse_team_config(map_of("own_share: 0.7\n")), config::ConfigError);
  EXPECT_THROW(parse_team_config(map_of("min_saturation: 2\n")), config::ConfigError);
  EXPECT_THROW(parse_team_config(map_of("colour: red\n")), config::ConfigError);
}

}  // namespace
}  // namespace twinsight::team
