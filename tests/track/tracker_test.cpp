#include "twinsight/track/tracker.hpp"

#include <gtest/gtest.h>

namespace twinsight::track {
namespace {

constexpr TimeNs kFrame = 40'000'000;  // 25 fps

Observation det(float cx, float cy, float w = 20, float h = 40) {
  Observation o;
  o.box = {cx - w / 2, cy - h / 2, w, h};
  o.score = 1.0F;
  return o;
}

TrackerConfig base() {
  TrackerConfig c;
  c.max_distance_px = 30;
  c.min_hits_frames = 3;
  c.min_hits_far_frames = 1;
  c.lazy_init_radius_px = 60;
  c.max_misses_frames = 2;
  c.buffer_length_frames = 5;
  return c;
}

TEST(Tracker, FollowsTwoTargetsWithStableIds) {
  Tracker tr(base(), {640, 480});
  EXPECT_NEAR(tr.c_max_px(), 800.0, 1e-9);
  for (int f = 0; f < 50; ++f) {
    const auto& ts = tr.update({det(100 + 3 * f, 200), det(400 - 2 * f, 100 + f)}, f * kFrame);
    ASSERT_EQ(ts.size(), 2u) << "frame " << f;
    EXPECT_EQ(ts[0].id, 0);
    EXPECT_EQ(ts[1].id, 1);
    EXPECT_EQ(ts[0].state, TrackletState::kConfirmed);  // greedy: far from everything
  }
  const auto& t = tr.tracklets()[0];
  EXPECT_NEAR(t.pos_px.x, 100 + 3 * 49, 1.0);
  EXPECT_NEAR(t.vel_px_s.x, 75.0, 5.0);  // 3 px/frame * 25 fps
  EXPECT_EQ(t.hits, 50);
  EXPECT_EQ(t.history.size(), 5u);  // buffer_length_frames
  EXPECT_EQ(t.history.front().stamp_ns, 49 * kFrame);
  EXPECT_TRUE(t.history.front().detected);
}

TEST(Tracker, SamplesNameTheObservationTheyWereAssociatedWith) {
  Tracker tr(base(), {640, 480});
  (void)tr.update({det(100, 200), det(400, 100)}, 0);
  // Same targets, the input in the other order, plus a miss of nothing: indices follow.
  const auto& ts = tr.update({det(402, 101), det(103, 200)}, kFrame);
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_EQ(ts[0].history.front().obs_index, 1);  // tracklet 0 (x ~ 100) took input 1
  EXPECT_EQ(ts[1].history.front().obs_index, 0);
  EXPECT_EQ(ts[0].history.back().obs_index, 0);  // at its creation it was input 0
  const auto& missed = tr.update({det(106, 200)}, 2 * kFrame);
  ASSERT_EQ(missed.size(), 2u);
  EXPECT_EQ(missed[0].history.front().obs_index, 0);
  EXPECT_FALSE(missed[1].history.front().detected);
  EXPECT_EQ(missed[1].history.front().obs_index, -1);
}

TEST(Tracker, LazyInitialisationNearExistingTracklet) {
  Tracker tr(base(), {640, 480});
  tr.update({det(100, 100)}, 0);
  // A second detection 40 px away (within lazy_init_radius, beyond D_max).
  auto ts = tr.update({det(100, 100), det(140, 100)}, kFrame);
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_EQ(ts[1].state, TrackletState::kTentative);
  ts = tr.update({det(100, 100), det(140, 100)}, 2 * kFrame);
  EXPECT_EQ(ts[1].state, TrackletState::kTentative);
  ts = tr.update({det(100, 100), det(140, 100)}, 3 * kFrame);
  EXPECT_EQ(ts[1].state, TrackletState::kConfirmed);  // third hit
}

TEST(Tracker, TentativeMissIsDeleted) {
  Tracker tr(base(), {640, 480});
  tr.update({det(100, 100)}, 0);
  tr.update({det(100, 100), det(140, 100)}, kFrame);
  const auto& ts = tr.update({det(100, 100)}, 2 * kFrame);
  ASSERT_EQ(ts.size(), 1u);
  EXPECT_EQ(ts[0].id, 0);
}

TEST(Tracker, LazyDeletion) {
  Tracker tr(base(), {640, 480});
  for (int f = 0; f < 5; ++f) tr.update({det(300, 300)}, f * kFrame);
  auto ts = tr.update({}, 5 * kFrame);
  ASSERT_EQ(ts.size(), 1u);
  EXPECT_EQ(ts[0].state, TrackletState::kLost);
  EXPECT_EQ(ts[0].misses, 1);
  EXPECT_FALSE(ts[0].history.front().detected);
  ts = tr.update({}, 6 * kFrame);
  ASSERT_EQ(ts.size(), 1u);  // max_misses_frames = 2
  ts = tr.update({}, 7 * kFrame);
  EXPECT_TRUE(ts.empty());
  EXPECT_EQ(tr.stats().deleted, 1u);
  // Recovery before deletion: a fresh tracker, one miss, then back.
  Tracker tr2(base(), {640, 480});
  for (int f = 0; f < 5; ++f) tr2.update({det(300, 300)}, f * kFrame);
  tr2.update({}, 5 * kFrame);
  ts = tr2.update({det(300, 300)}, 6 * kFrame);
  ASSERT_EQ(ts.size(), 1u);
  EXPECT_EQ(ts[0].id, 0);
  EXPECT_EQ(ts[0].state, TrackletState::kConfirmed);
  EXPECT_EQ(ts[0].misses, 0);
}

TEST(Tracker, GateRejectsFarDetection) {
  Tracker tr(base(), {640, 480});
  tr.update({det(100, 100)}, 0);
  // 200 px jump: beyond D_max (C_ij = C_max) -> not associated, new tracklet.
  const auto& ts = tr.update({det(300, 100)}, kFrame);
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_EQ(ts[0].state, TrackletState::kLost);
  EXPECT_EQ(ts[1].id, 1);
}

TEST(Tracker, HungarianResolvesCrossing) {
  // Tracklets A at 100, B at 120; detections at 111 and 131. Greedy nearest-first
  // would give 111 to B (9 px) and leave A without a partner (131 is beyond
  // D_max); the Hungarian solution A-111, B-131 costs 22 px in total.
  TrackerConfig c = base();
  c.lazy_init_radius_px = 0;
  Tracker tr(c, {640, 480});
  tr.update({det(100, 100), det(120, 100)}, 0);
  const auto& ts = tr.update({det(131, 100), det(111, 100)}, kFrame);
  ASSERT_EQ(ts.size(), 2u);
  ASSERT_TRUE(ts[0].history.front().detected);
  ASSERT_TRUE(ts[1].history.front().detected);
  EXPECT_NEAR(ts[0].history.front().obs.box.x + 10, 111, 1e-3);
  EXPECT_NEAR(ts[1].history.front().obs.box.x + 10, 131, 1e-3);
}

TEST(Tracker, DroppedFramesUseRealTimeSteps) {
  TrackerConfig c = base();
  c.max_distance_px = 15;
  Tracker tr(c, {640, 480});
  // 5 px per frame = 125 px/s. Then frames 20..29 are dropped: the target moves
  // 55 px, which only the dT-aware prediction brings within D_max.
  int f = 0;
  for (; f < 20; ++f) tr.update({det(50 + 5 * f, 200)}, f * kFrame);
  f = 30;
  const auto& ts = tr.update({det(50 + 5 * f, 200)}, f * kFrame);
  ASSERT_EQ(ts.size(), 1u);
  EXPECT_EQ(ts[0].id, 0);
  EXPECT_TRUE(ts[0].history.front().detected);
}

TEST(Tracker, NonMonotonicStampIsCounted) {
  Tracker tr(base(), {640, 480});
  tr.update({det(100, 100)}, 10 * kFrame);
  tr.update({det(100, 100)}, 5 * kFrame);
  EXPECT_EQ(tr.stats().non_monotonic_stamps, 1u);
  EXPECT_EQ(tr.tracklets().size(), 1u);
}

TEST(Tracker, SetConfigAppliesFromNextUpdate) {
  Tracker tr(base(), {640, 480});
  tr.update({det(100, 100)}, 0);
  TrackerConfig c = base();
  c.max_distance_px = 500;
  tr.set_config(c);
  EXPECT_DOUBLE_EQ(tr.config().max_distance_px, 30);
  const auto& ts = tr.update({det(300, 100)}, kFrame);
  EXPECT_DOUBLE_EQ(tr.config().max_distance_px, 500);
  ASSERT_EQ(ts.size(), 1u);  // associated despite the jump
}

TEST(Tracker, IgnoresLowScoreAndEmptyBoxes) {
  TrackerConfig c = base();
  c.min_detection_score = 0.5F;
  Tracker tr(c, {640, 480});
  Observation low = det(100, 100);
  low.score = 0.1F;
  Observation empty = det(300, 100, 0, 0);
  const auto& ts = tr.update({low, empty}, 0);
  EXPECT_TRUE(ts.empty());
  EXPECT_EQ(tr.stats().ignored_detections, 2u);
}

TEST(Tracker, CentreIouCostAssociates) {
  TrackerConfig c = base();
  c.cost = AssociationCost::kCentreIou;
  c.min_iou = 0.2;
  Tracker tr(c, {640, 480});
  for (int f = 0; f < 10; ++f) {
    const auto& ts = tr.update({det(100 + 2 * f, 100), det(300, 100 + f)}, f * kFrame);
    ASSERT_EQ(ts.size(), 2u);
    EXPECT_EQ(ts[1].id, 1);
  }
}

TEST(TrackerConfig, ParsesAndValidates) {
  const auto m = config::Map::load_string(
      "cost: centre_iou\nmax_distance_px: 42\nmin_hits_frames: 4\nmeasurement_noise_px: 3\n",
      "t.yaml");
  const TrackerConfig c = parse_tracker_config(m);
  EXPECT_EQ(c.cost, AssociationCost::kCentreIou);
  EXPECT_DOUBLE_EQ(c.max_distance_px, 42);
  EXPECT_EQ(c.min_hits_frames, 4);
  EXPECT_DOUBLE_EQ(c.noise.measurement_noise_px, 3);
  EXPECT_THROW(parse_tracker_config(config::Map::load_string("max_distance_px: -3\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_tracker_config(config::Map::load_string("bogus_key: 1\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_tracker_config(config::Map::load_string("cost: iou\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(Tracker(TrackerConfig{}, {0, 480}), std::invalid_argument);
}

// A detection with a heading (and a valid ground point when `ground`).
Observation headed(float cx, float cy, double rel_rad, bool ground = true) {
  Observation o = det(cx, cy);
  o.has_heading = true;
  o.rel_heading_rad = rel_rad;
  o.heading_confidence = 0.25;
  o.abs_heading_rad = rel_rad + 1.0;
  o.ground_status = ground ? GroundStatus::kValid : GroundStatus::kAboveHorizon;
  return o;
}

TEST(TrackerAmend, AmendsTheNewestSampleOfTheRightTracklet) {
  Tracker tr(base(), {640, 480});
  tr.update({headed(100, 100, 0.1), headed(400, 300, 0.2)}, 0);
  const auto& ts = tr.update({headed(102, 100, 0.3), headed(402, 300, 0.4)}, kFrame);
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_EQ(tr.amend_newest_heading(1, kFrame, {-1.5, 2.5, 0.9}), AmendResult::kAmended);
  const Observation& amended = tr.tracklets()[1].history.front().obs;
  EXPECT_EQ(amended.rel_heading_rad, -1.5);
  EXPECT_EQ(amended.abs_heading_rad, 2.5);
  EXPECT_EQ(amended.heading_confidence, 0.9);
  EXPECT_EQ(amended.box, headed(402, 300, 0.4).box);  // nothing else changes
  // The older sample and the other tracklet keep their headings.
  EXPECT_EQ(tr.tracklets()[1].history[1].obs.rel_heading_rad, 0.2);
  const Observation& other = tr.tracklets()[0].history.front().obs;
  EXPECT_EQ(other.rel_heading_rad, 0.3);
  EXPECT_EQ(other.heading_confidence, 0.25);
  EXPECT_EQ(&ts, &tr.tracklets());  // update()'s reference sees the amendment
}

TEST(TrackerAmend, UnknownIdGivesTheStatus) {
  Tracker tr(base(), {640, 480});
  EXPECT_EQ(tr.amend_newest_heading(0, 0, {}), AmendResult::kUnknownTrack);  // no tracklet yet
  tr.update({headed(100, 100, 0.1)}, 0);
  EXPECT_EQ(tr.amend_newest_heading(7, 0, {}), AmendResult::kUnknownTrack);
  EXPECT_EQ(tr.amend_newest_heading(-1, 0, {}), AmendResult::kUnknownTrack);
  EXPECT_STREQ(to_string(AmendResult::kUnknownTrack), "unknown_track");
  EXPECT_EQ(tr.tracklets()[0].history.front().obs.rel_heading_rad, 0.1);
}

TEST(TrackerAmend, MissedFrameOrOtherStampGivesNoSample) {
  Tracker tr(base(), {640, 480});
  tr.update({headed(100, 100, 0.1)}, 0);
  EXPECT_EQ(tr.amend_newest_heading(0, kFrame, {}), AmendResult::kNoSample);  // not this stamp
  tr.update({}, kFrame);  // missed: the newest sample holds no detection
  ASSERT_EQ(tr.tracklets().size(), 1u);
  EXPECT_EQ(tr.amend_newest_heading(0, kFrame, {}), AmendResult::kNoSample);
  EXPECT_EQ(tr.tracklets()[0].history[1].obs.rel_heading_rad, 0.1);
}

TEST(TrackerAmend, DetectionWithoutHeadingIsNotAmended) {
  Tracker tr(base(), {640, 480});
  tr.update({det(100, 100)}, 0);
  EXPECT_EQ(tr.amend_newest_heading(0, 0, {1.0, 1.0, 1.0}), AmendResult::kNoHeading);
  EXPECT_EQ(tr.tracklets()[0].history.front().obs.heading_confidence, 0.0);
}

TEST(TrackerAmend, AbsoluteHeadingOnlyWithAValidGroundPoint) {
  Tracker tr(base(), {640, 480});
  tr.update({headed(100, 100, 0.1, /*ground=*/false)}, 0);
  EXPECT_EQ(tr.amend_newest_heading(0, 0, {0.7, 2.0, 0.5}), AmendResult::kAmended);
  const Observation& o = tr.tracklets()[0].history.front().obs;
  EXPECT_EQ(o.rel_heading_rad, 0.7);
  EXPECT_DOUBLE_EQ(o.abs_heading_rad, 1.1);  // undefined above the horizon: left as it was
}

TEST(TrackerAmend, LaterFramesSeeTheAmendedValue) {
  Tracker tr(base(), {640, 480});
  tr.update({headed(100, 100, 0.1)}, 0);
  ASSERT_EQ(tr.amend_newest_heading(0, 0, {-0.6, 0.4, 0.8}), AmendResult::kAmended);
  for (int f = 1; f < 4; ++f) {
    const std::vector<Tracklet> copy = tr.update({headed(100 + f, 100, 0.1 * f)}, f * kFrame);
    ASSERT_EQ(copy.size(), 1u);
    ASSERT_EQ(copy[0].history.size(), static_cast<std::size_t>(f + 1));
    const Observation& first = copy[0].history.back().obs;  // the frame-0 sample
    EXPECT_EQ(first.rel_heading_rad, -0.6) << "frame " << f;
    EXPECT_EQ(first.abs_heading_rad, 0.4);
    EXPECT_EQ(first.heading_confidence, 0.8);
    EXPECT_EQ(copy[0].history.front().obs.rel_heading_rad, 0.1 * f);  // newest: raw
  }
}

}  // namespace
}  // namespace twinsight::track
