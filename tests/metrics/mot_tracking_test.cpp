#include "twinsight/metrics/mot_tracking.hpp"

#include <array>

#include <gtest/gtest.h>

namespace twinsight::metrics {
namespace {

MotRow detection(int frame, double x, double y, double conf) {
  MotRow r;
  r.frame = frame;
  r.left_px = x;
  r.top_px = y;
  r.width_px = 20;
  r.height_px = 40;
  r.conf = conf;
  return r;
}

TEST(MotTracking, DetectionRowsBecomeTrackerInput) {
  const auto dets = to_box_detections({detection(3, 10.5, 20.0, 0.75)});
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].frame, 3);
  EXPECT_EQ(dets[0].box, cv::Rect2f(10.5F, 20.0F, 20.0F, 40.0F));
  EXPECT_FLOAT_EQ(dets[0].score, 0.75F);
}

TEST(MotTracking, TrackedBoxesBecomeResultRows) {
  const auto rows = to_mot_rows({{4, 2, cv::Rect2f(1, 2, 3, 4), 0.5F}});
  ASSERT_EQ(rows.size(), 1u);
  const MotRow& r = rows[0];
  EXPECT_EQ((std::array{r.frame, r.id}), (std::array{4, 2}));
  EXPECT_EQ((std::array{r.left_px, r.top_px, r.width_px, r.height_px, r.conf}),
            (std::array{1.0, 2.0, 3.0, 4.0, 0.5}));
}

TEST(MotTracking, TracksAMovingBox) {
  std::vector<MotRow> dets;
  for (int f = 1; f <= 10; ++f) dets.push_back(detection(f, 100 + 2 * f, 100, 1.0));
  const auto rows = track_mot(dets, {}, {});
  ASSERT_EQ(rows.size(), 10u);  // greedy initialisation: every frame reported
  for (const MotRow& r : rows) EXPECT_EQ(r.id, rows[0].id);
  EXPECT_EQ(rows.back().frame, 10);
}

TEST(MotTracking, ConfigReadsBothSectionsAndRejectsOthers) {
  const auto c = parse_mot_tracking_config(config::Map::load_string(
      "tracker: {max_distance_px: 33}\nmot: {fps: 12}\n", "t.yaml"));
  EXPECT_EQ(c.tracker.max_distance_px, 33.0);
  EXPECT_EQ(c.sequence.fps, 12.0);
  EXPECT_THROW(parse_mot_tracking_config(config::Map::load_string("trackers: {}\n", "t.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace twinsight::metrics
