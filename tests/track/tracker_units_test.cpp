// Tracker parameters in seconds and in image heights: the deletion rule, the
// length resolution, their keys, and that one config gives the same tracks
// across frame rates and image sizes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "twinsight/track/tracker.hpp"

namespace twinsight::track {
namespace {

Observation det(float cx, float cy, float scale = 1.0F) {
  Observation o;
  o.box = {(cx - 10) * scale, (cy - 20) * scale, 20 * scale, 40 * scale};
  o.score = 1.0F;
  return o;
}

std::string parse_error(const std::string& yaml) {
  try {
    parse_tracker_config(config::Map::load_string(yaml, "t.yaml"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(LostTooLong, FramesRuleCountsMissesTimeRuleCountsSeconds) {
  TrackerConfig c;
  c.max_misses_frames = 3;
  EXPECT_FALSE(lost_too_long(3, from_seconds(100.0), c));
  EXPECT_TRUE(lost_too_long(4, 0, c));
  c.deletion = DeletionRule::kLostTime;
  c.max_lost_s = 0.25;
  EXPECT_FALSE(lost_too_long(1000, from_seconds(0.25), c));
  EXPECT_TRUE(lost_too_long(1, from_seconds(0.25) + 1, c));
}

TEST(ResolveLengths, ImageHeightsBecomePixels) {
  TrackerConfig c;
  c.max_distance_px = 7;
  c.image_heights.lazy_init_radius = 0.25;
  c.image_heights.measurement_noise = 0.01;
  c.image_heights.jerk_psd = 0.5;
  c.image_heights.initial_velocity_std = 0.5;
  c.image_heights.initial_acceleration_std = 2.0;
  const TrackerConfig r = resolve_lengths(c, {640, 480});
  EXPECT_DOUBLE_EQ(r.max_distance_px, 7);  // given in pixels: unchanged
  EXPECT_DOUBLE_EQ(r.lazy_init_radius_px, 120);
  EXPECT_DOUBLE_EQ(r.noise.measurement_noise_px, 4.8);
  EXPECT_DOUBLE_EQ(r.noise.jerk_psd_px2_s5, 0.5 * 480 * 480);
  EXPECT_DOUBLE_EQ(r.noise.initial_velocity_std_px_s, 240);
  EXPECT_DOUBLE_EQ(r.noise.initial_acceleration_std_px_s2, 960);
  const TrackerConfig twice = resolve_lengths(r, {640, 480});
  EXPECT_DOUBLE_EQ(twice.lazy_init_radius_px, 120);
  EXPECT_DOUBLE_EQ(resolve_lengths(c, {1920, 1080}).lazy_init_radius_px, 270);
}

TEST(TrackerConfigUnits, KeysInSecondsAndImageHeights) {
  const TrackerConfig c = parse_tracker_config(config::Map::load_string(
      "max_distance_image_heights: 0.1\nlazy_init_radius_image_heights: 0.2\n"
      "measurement_noise_image_heights: 0.01\njerk_psd_image_heights2_s5: 0.002\n"
      "max_lost_s: 0.5\n",
      "t.yaml"));
  EXPECT_EQ(c.deletion, DeletionRule::kLostTime);
  EXPECT_DOUBLE_EQ(c.max_lost_s, 0.5);
  ASSERT_TRUE(c.image_heights.max_distance.has_value());
  EXPECT_DOUBLE_EQ(*c.image_heights.max_distance, 0.1);
  EXPECT_DOUBLE_EQ(*c.image_heights.jerk_psd, 0.002);
  EXPECT_FALSE(c.image_heights.initial_velocity_std.has_value());
  EXPECT_EQ(
      parse_tracker_config(config::Map::load_string("max_misses_frames: 4\n", "t.yaml")).deletion,
      DeletionRule::kMissedFrames);

  const std::string both = parse_error("max_distance_px: 40\nmax_distance_image_heights: 0.1\n");
  EXPECT_NE(both.find("t.yaml"), std::string::npos) << both;
  EXPECT_NE(both.find("either max_distance_px or max_distance_image_heights"), std::string::npos)
      << both;
  EXPECT_NE(parse_error("max_misses_frames: 4\nmax_lost_s: 0.5\n")
                .find("either max_misses_frames or max_lost_s"),
            std::string::npos);
  EXPECT_NE(parse_error("max_lost_s: -1\n").find("max_lost_s"), std::string::npos);
  EXPECT_NE(parse_error("measurement_noise_image_heights: 0\n").find("measurement_noise"),
            std::string::npos);
}

/// The ids a tracker gives one target seen for 1 s, unseen for `gap_s`, seen again
/// for 0.5 s at the place it would have walked to, at `fps`.
std::vector<int> ids_over_gap(const TrackerConfig& c, double fps, double gap_s) {
  Tracker tr(c, {640, 480});
  std::vector<int> ids;
  const auto frames = static_cast<int>((1.5 + gap_s) * fps);
  for (int f = 0; f < frames; ++f) {
    const double t_s = f / fps;
    const bool seen = t_s < 1.0 || t_s >= 1.0 + gap_s;
    std::vector<Observation> d;
    if (seen) d.push_back(det(static_cast<float>(100 + 20 * t_s), 200));
    for (const Tracklet& t : tr.update(d, from_seconds(t_s))) {
      if (seen && (ids.empty() || ids.back() != t.id)) ids.push_back(t.id);
    }
  }
  return ids;
}

TEST(TrackerUnits, LostTimeHoldsAcrossFrameRates) {
  TrackerConfig c;
  c.deletion = DeletionRule::kLostTime;
  c.max_lost_s = 0.25;
  for (const double fps : {10.0, 50.0}) {
    SCOPED_TRACE(fps);
    EXPECT_EQ(ids_over_gap(c, fps, 0.2), std::vector<int>({0}));     // kept over the gap
    EXPECT_EQ(ids_over_gap(c, fps, 0.3), std::vector<int>({0, 1}));  // deleted: a new id
  }
  // The frame rule with the same 0.25 s at 10 fps (2 frames) drops the target at 50 fps.
  TrackerConfig frames;
  frames.max_misses_frames = 2;
  EXPECT_EQ(ids_over_gap(frames, 10.0, 0.2), std::vector<int>({0}));
  EXPECT_EQ(ids_over_gap(frames, 50.0, 0.2), std::vector<int>({0, 1}));
}

/// Centres of every tracklet after each update: one target stepping by 12 px a
/// frame (scaled by `scale`) and jumping 25 px at frame 10, in an image 480 * scale high.
std::vector<cv::Point2f> run_scaled(const TrackerConfig& c, float scale, std::vector<int>& ids) {
  Tracker tr(c, {static_cast<int>(640 * scale), static_cast<int>(480 * scale)});
  std::vector<cv::Point2f> out;
  for (int f = 0; f < 20; ++f) {
    const float x = 100.0F + 12.0F * static_cast<float>(f) + (f >= 10 ? 25.0F : 0.0F);
    for (const Tracklet& t : tr.update({det(x, 200, scale)}, f * 40'000'000LL)) {
      out.push_back(t.pos_px * (1.0F / scale));
      ids.push_back(t.id);
    }
  }
  return out;
}

TEST(TrackerUnits, ImageHeightLengthsScaleWithTheImage) {
  TrackerConfig rel;
  rel.image_heights.max_distance = 30.0 / 480;
  rel.image_heights.lazy_init_radius = 60.0 / 480;
  rel.image_heights.measurement_noise = 4.0 / 480;
  rel.image_heights.jerk_psd = 2e4 / (480.0 * 480.0);
  rel.image_heights.initial_velocity_std = 150.0 / 480;
  rel.image_heights.initial_acceleration_std = 300.0 / 480;
  std::vector<int> ids1;
  std::vector<int> ids2;
  const auto small = run_scaled(rel, 1.0F, ids1);
  const auto big = run_scaled(rel, 2.0F, ids2);
  EXPECT_EQ(ids1, ids2);
  ASSERT_EQ(small.size(), big.size());
  for (std::size_t k = 0; k < small.size(); ++k) {
    EXPECT_NEAR(small[k].x, big[k].x, 1e-2);
    EXPECT_NEAR(small[k].y, big[k].y, 1e-2);
  }
  // The same values as pixels hold at 480 px but not at 960 px (the jump outgrows D_max).
  const TrackerConfig px = resolve_lengths(rel, {640, 480});
  TrackerConfig px_only = px;
  px_only.image_heights = {};
  std::vector<int> ids_px1;
  std::vector<int> ids_px2;
  (void)run_scaled(px_only, 1.0F, ids_px1);
  (void)run_scaled(px_only, 2.0F, ids_px2);
  EXPECT_EQ(ids_px1, ids1);
  EXPECT_NE(ids_px2, ids1);
}

}  // namespace
}  // namespace twinsight::track
