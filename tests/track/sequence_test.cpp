#include "twinsight/track/sequence.hpp"

#include <gtest/gtest.h>

namespace twinsight::track {
namespace {

TEST(TrackSequence, ReportsConfirmedDetectedBoxesWithPositiveIds) {
  std::vector<BoxDetection> dets;
  for (int f = 1; f <= 10; ++f) {
    if (f == 6) continue;  // a frame without detections: the tracklet is lost there
    dets.push_back({f, cv::Rect2f(100.0F + 2.0F * f, 50.0F, 20.0F, 40.0F), 0.9F});
  }
  TrackerConfig c;
  c.min_hits_far_frames = 3;
  const auto out = track_sequence(dets, c);
  ASSERT_EQ(out.size(), 10u - 1u - 2u);  // frame 6 missing, frames 1-2 tentative
  EXPECT_EQ(out.front().frame, 3);
  for (const TrackedBox& b : out) {
    EXPECT_EQ(b.id, 1);
    EXPECT_NE(b.frame, 6);
  }
  SequenceOptions o;
  o.backfill_tentative = true;
  o.report = ReportPolicy::kConfirmedAndLost;
  o.box = BoxSource::kDetection;
  const auto all = track_sequence(dets, c, o);
  ASSERT_EQ(all.size(), 10u);  // backfilled frames 1-2 and the predicted frame 6
  EXPECT_EQ(all.front().frame, 1);
  EXPECT_FLOAT_EQ(all.front().box.x, 102.0F);  // the detection's own box
}

TEST(TrackSequence, ParsesOptions) {
  const auto m = config::Map::load_string(
      "fps: 30\nimage_width_px: 1280\nimage_height_px: 720\nreport: confirmed_and_lost\n"
      "box: detection\nbackfill_tentative: true\n",
      "mot.yaml");
  const SequenceOptions o = parse_sequence_options(m);
  EXPECT_DOUBLE_EQ(o.fps, 30.0);
  EXPECT_EQ(o.image_size, cv::Size(1280, 720));
  EXPECT_EQ(o.report, ReportPolicy::kConfirmedAndLost);
  EXPECT_EQ(o.box, BoxSource::kDetection);
  EXPECT_TRUE(o.backfill_tentative);
  EXPECT_THROW(parse_sequence_options(config::Map::load_string("fps: 0\n", "mot.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace twinsight::track
