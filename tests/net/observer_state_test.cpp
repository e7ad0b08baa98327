#include "twinsight/net/observer_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "twinsight/core/angle.hpp"

namespace twinsight::net {
namespace {

constexpr TimeNs kMs = 1'000'000;
// Sender clock runs 5 s behind the local one; every sample arrives 10 ms after its stamp.
constexpr TimeNs kOffset = 5000 * kMs;
constexpr TimeNs kLatency = 10 * kMs;

ObserverValues joints(double pan, double tilt) {
  ObserverValues v;
  v.pan_rad = pan;
  v.tilt_rad = tilt;
  return v;
}

/// Adds a sample stamped `stamp` (sender clock) that arrives with the fixed latency.
ObserverAddResult add_at(ObserverStore& s, ObserverInput in, TimeNs stamp, const ObserverValues& v) {
  return s.add(in, stamp + kOffset + kLatency, stamp, v);
}

TEST(ObserverStore, EverythingIsMissingBeforeTheFirstSample) {
  ObserverStore s;
  const ObserverSample got = s.sample_at(1000 * kMs);
  for (InputStatus st : got.status) EXPECT_EQ(st, InputStatus::kMissing);
  const ObserverStoreCounters c = s.counters();
  EXPECT_EQ(c.samples, 1U);
  for (const auto& k : c.inputs) EXPECT_EQ(k.frames_missing, 1U);
}

TEST(ObserverStore, InterpolatesAtTheFramesStampAcrossTheClockOffset) {
  ObserverStore s;
  ASSERT_EQ(add_at(s, ObserverInput::kHeadJoints, 100 * kMs, joints(0.1, 0.3)), ObserverAddResult::kOk);
  ASSERT_EQ(add_at(s, ObserverInput::kHeadJoints, 133 * kMs, joints(0.2, 0.4)), ObserverAddResult::kOk);
  // Offset estimate = min delay 5010 ms (assumed_min_latency 0): local 5121 ms is sender
  // 111 ms, 11/33 of the way from the 100 ms sample to the 133 ms one.
  const ObserverSample got = s.sample_at(kOffset + kLatency + 111 * kMs);
  ASSERT_EQ(got.of(ObserverInput::kHeadJoints), InputStatus::kFresh);
  EXPECT_NEAR(got.values.pan_rad, 0.1 + 0.1 * 11.0 / 33.0, 1e-12);
  EXPECT_NEAR(got.values.tilt_rad, 0.3 + 0.1 * 11.0 / 33.0, 1e-12);
  EXPECT_EQ(got.of(ObserverInput::kHeading), InputStatus::kMissing);
  EXPECT_EQ(got.of(ObserverInput::kTrunk), InputStatus::kMissing);
}

TEST(ObserverStore, AnglesInterpolateTheShortWayAroundAndWrap) {
  ObserverStore s;
  ObserverValues a, b;
  a.heading_rad = kPi - 0.1;
  b.heading_rad = -kPi + 0.1;  // 0.2 rad further counter-clockwise
  add_at(s, ObserverInput::kHeading, 0, a);
  add_at(s, ObserverInput::kHeading, 100 * kMs, b);
  const ObserverSample mid = s.sample_at(kOffset + kLatency + 50 * kMs);
  ASSERT_EQ(mid.of(ObserverInput::kHeading), InputStatus::kFresh);
  EXPECT_NEAR(std::abs(mid.values.heading_rad), kPi, 1e-9);
  const ObserverSample q = s.sample_at(kOffset + kLatency + 75 * kMs);
  EXPECT_NEAR(q.values.heading_rad, -kPi + 0.05, 1e-9);
}

TEST(ObserverStore, FieldPoseInterpolatesCoordinatesLinearlyAndHoldsTheCovariance) {
  ObserverStore s;
  ObserverValues a, b;
  a.field_x_m = 3.0;   // beyond pi: must not be wrapped
  a.field_y_m = -4.0;
  a.field_theta_rad = 3.0;
  a.has_field_cov = true;
  a.field_cov = {0.1, 0, 0, 0.2, 0, 0.05};
  b = a;
  b.field_x_m = 4.0;
  b.field_theta_rad = -3.0;
  b.field_cov = {0.3, 0, 0, 0.4, 0, 0.06};
  add_at(s, ObserverInput::kFieldPose, 0, a);
  add_at(s, ObserverInput::kFieldPose, 100 * kMs, b);
  const ObserverSample got = s.sample_at(kOffset + kLatency + 25 * kMs);
  ASSERT_EQ(got.of(ObserverInput::kFieldPose), InputStatus::kFresh);
  EXPECT_NEAR(got.values.field_x_m, 3.25, 1e-12);
  EXPECT_NEAR(got.values.field_y_m, -4.0, 1e-12);
  EXPECT_NEAR(got.values.field_theta_rad, wrap_angle(3.0 + 0.25 * wrap_angle(-6.0)), 1e-12);
  EXPECT_TRUE(got.values.has_field_cov);
  EXPECT_EQ(got.values.field_cov[0], 0.1);  // the older sample's
}

TEST(ObserverStore, StaleWhenTheNewestArrivalIsTooOldOrTheGapTooWide) {
  HeadingStoreConfig cfg;
  cfg.stale_after_ms = 500;
  cfg.max_gap_ms = 250;
  cfg.max_extrapolation_ms = 100;
  ObserverStore s(cfg);
  add_at(s, ObserverInput::kHeadJoints, 0, joints(0.0, 0.0));
  const TimeNs t0 = kOffset + kLatency;  // local time of sender stamp 0
  EXPECT_EQ(s.sample_at(t0 + 100 * kMs).of(ObserverInput::kHeadJoints), InputStatus::kFresh);
  EXPECT_EQ(s.sample_at(t0 + 101 * kMs).of(ObserverInput::kHeadJoints), InputStatus::kStale);
  add_at(s, ObserverInput::kHeadJoints, 1000 * kMs, joints(1.0, 0.0));  // 1 s gap
  EXPECT_EQ(s.sample_at(t0 + 500 * kMs).of(ObserverInput::kHeadJoints), InputStatus::kStale);
  // Near an end of the gap: held.
  const ObserverSample near = s.sample_at(t0 + 950 * kMs);
  EXPECT_EQ(near.of(ObserverInput::kHeadJoints), InputStatus::kFresh);
  EXPECT_EQ(near.values.pan_rad, 1.0);
  // The newest arrival (local t0 + 1000 ms) more than 500 ms before the frame: stale.
  EXPECT_EQ(s.sample_at(t0 + 1501 * kMs).of(ObserverInput::kHeadJoints), InputStatus::kStale);
  const ObserverStoreCounters c = s.counters();
  const ObserverInputCounters& k = c.of(ObserverInput::kHeadJoints);
  EXPECT_EQ(k.frames_fresh, 2U);
  EXPECT_EQ(k.frames_stale, 3U);
  EXPECT_EQ(k.last_status, InputStatus::kStale);
  EXPECT_EQ(c.of(ObserverInput::kTrunk).frames_missing, 5U);
}

TEST(ObserverStore, RejectsNonFiniteAndOutOfRangeAndCountsThem) {
  ObserverStore s;
  EXPECT_EQ(add_at(s, ObserverInput::kHeadJoints, 0, joints(std::nan(""), 0.0)),
            ObserverAddResult::kNonFinite);
  EXPECT_EQ(add_at(s, ObserverInput::kHeadJoints, 0, joints(0.0, 7.0)),
            ObserverAddResult::kOutOfRange);
  ObserverValues f;
  f.field_x_m = 101.0;
  EXPECT_EQ(add_at(s, ObserverInput::kFieldPose, 0, f), ObserverAddResult::kOutOfRange);
  f.field_x_m = 1.0;
  f.has_field_cov = true;
  f.field_cov[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(add_at(s, ObserverInput::kFieldPose, 0, f), ObserverAddResult::kNonFinite);
  const ObserverStoreCounters c = s.counters();
  EXPECT_EQ(c.of(ObserverInput::kHeadJoints).rejected, 2U);
  EXPECT_EQ(c.of(ObserverInput::kFieldPose).rejected, 2U);
  EXPECT_EQ(s.sample_at(kOffset).of(ObserverInput::kHeadJoints), InputStatus::kMissing);
}

TEST(ObserverStore, DuplicatesOutOfOrderAndLatencyJitter) {
  ObserverStore s;
  add_at(s, ObserverInput::kTrunk, 100 * kMs, ObserverValues{});
  EXPECT_EQ(add_at(s, ObserverInput::kTrunk, 100 * kMs, ObserverValues{}), ObserverAddResult::kDuplicate);
  ObserverValues late;
  late.trunk_pitch_rad = 0.2;
  // Stamp 200 ms arrives 80 ms late (jitter), after stamp 233 ms: inserted in order.
  ObserverValues newer;
  newer.trunk_pitch_rad = 0.4;
  ASSERT_EQ(s.add(ObserverInput::kTrunk, kOffset + kLatency + 233 * kMs, 233 * kMs, newer),
            ObserverAddResult::kOk);
  ASSERT_EQ(s.add(ObserverInput::kTrunk, kOffset + 280 * kMs, 200 * kMs, late), ObserverAddResult::kOk);
  const ObserverSample got = s.sample_at(kOffset + kLatency + 200 * kMs);
  ASSERT_EQ(got.of(ObserverInput::kTrunk), InputStatus::kFresh);
  EXPECT_NEAR(got.values.trunk_pitch_rad, 0.2, 1e-12);
  const ObserverStoreCounters c = s.counters();
  EXPECT_EQ(c.of(ObserverInput::kTrunk).duplicates, 1U);
  EXPECT_EQ(c.of(ObserverInput::kTrunk).out_of_order, 1U);
}

TEST(ObserverStore, SenderClockJumpRestartsTheChannel) {
  HeadingStoreConfig cfg;
  cfg.clock_jump_ms = 1000;
  cfg.clock_jump_samples = 2;
  ObserverStore s(cfg);
  for (int i = 0; i < 5; ++i) add_at(s, ObserverInput::kHeading, i * 33 * kMs, ObserverValues{});
  // The sender's clock steps back by 60 s: delays jump up by 60 s.
  const TimeNs back = 60'000 * kMs;
  const TimeNs t = 200 * kMs;
  EXPECT_EQ(s.add(ObserverInput::kHeading, t + kOffset + kLatency, t - back, ObserverValues{}),
            ObserverAddResult::kClockSuspect);
  EXPECT_EQ(s.add(ObserverInput::kHeading, t + 33 * kMs + kOffset + kLatency, t + 33 * kMs - back,
                  ObserverValues{}),
            ObserverAddResult::kClockReset);
  const ObserverStoreCounters c = s.counters();
  EXPECT_EQ(c.of(ObserverInput::kHeading).clock_suspect, 1U);
  EXPECT_EQ(c.of(ObserverInput::kHeading).clock_resets, 1U);
  // Sampled with the new offset: fresh.
  EXPECT_EQ(s.sample_at(t + 33 * kMs + kOffset + kLatency).of(ObserverInput::kHeading),
            InputStatus::kFresh);
}

TEST(ObserverStore, LinearExtrapolationWhenConfigured) {
  HeadingStoreConfig cfg;
  cfg.extrapolation = Extrapolation::kLinear;
  ObserverStore s(cfg);
  add_at(s, ObserverInput::kHeadJoints, 0, joints(0.0, 0.0));
  add_at(s, ObserverInput::kHeadJoints, 50 * kMs, joints(0.1, -0.1));
  const ObserverSample got = s.sample_at(kOffset + kLatency + 100 * kMs);
  ASSERT_EQ(got.of(ObserverInput::kHeadJoints), InputStatus::kFresh);
  EXPECT_NEAR(got.values.pan_rad, 0.2, 1e-12);
  EXPECT_NEAR(got.values.tilt_rad, -0.2, 1e-12);
}

TEST(ObserverStore, ConcurrentWriterAndReaderSeeConsistentSamples) {
  ObserverStore s;
  std::thread writer([&] {
    for (int i = 0; i < 2000; ++i) {
      add_at(s, ObserverInput::kHeadJoints, i * kMs, joints(0.001 * i, 0.3));
    }
  });
  for (int i = 0; i < 2000; ++i) {
    const ObserverSample got = s.sample_at(kOffset + kLatency + i * kMs);
    if (got.of(ObserverInput::kHeadJoints) == InputStatus::kFresh) {
      EXPECT_NEAR(got.values.tilt_rad, 0.3, 1e-12);
    }
  }
  writer.join();
  EXPECT_EQ(s.counters().of(ObserverInput::kHeadJoints).added, 2000U);
}

TEST(ObserverStore, TwentyPercentLossAndHundredMsLatencyKeepThePanWithinInterpolationError) {
  // A 0.2 Hz +-0.8 rad head scan at 30 Hz, every 5th sample lost, 100 ms latency with a
  // deterministic 0..20 ms jitter; frames at 30 Hz in between, each sampled at its stamp.
  ObserverStore s;
  const auto pan = [](TimeNs t) { return 0.8 * std::sin(2 * kPi * 0.2 * to_seconds(t)); };
  const TimeNs period = 33'333'333;
  double worst = 0.0;
  int fresh = 0;
  for (int i = 0; i < 300; ++i) {
    const TimeNs stamp = i * period;
    if (i % 5 != 4) {
      const TimeNs latency = 100 * kMs + (i * 7 % 21) * kMs;
      ASSERT_EQ(s.add(ObserverInput::kHeadJoints, stamp + kOffset + latency, stamp,
                      joints(pan(stamp), 0.3)),
                ObserverAddResult::kOk);
    }
    // The frame exposed 150 ms ago, processed now: its stamp, on the local clock.
    const TimeNs frame = stamp - 150 * kMs + period / 2;
    if (frame < 0) continue;
    const ObserverSample got = s.sample_at(frame + kOffset + 100 * kMs);
    if (got.of(ObserverInput::kHeadJoints) != InputStatus::kFresh) continue;
    ++fresh;
    worst = std::max(worst, std::abs(got.values.pan_rad - pan(frame)));
  }
  EXPECT_GE(fresh, 290);
  // Linear interpolation over <= 67 ms of a 0.2 Hz scan: error <= 0.8 (2 pi 0.2)^2 dt^2 / 8
  // = 0.7e-3 rad.
  EXPECT_LT(worst, 2e-3);
}

TEST(ObserverStore, BadConfigThrowsAtStartUp) {
  HeadingStoreConfig cfg;
  cfg.history_samples = 1;
  EXPECT_THROW(ObserverStore{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace twinsight::net
