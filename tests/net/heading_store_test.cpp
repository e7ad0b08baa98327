#include "twinsight/net/heading_store.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "twinsight/core/angle.hpp"

namespace twinsight::net {
namespace {

constexpr TimeNs kMs = 1'000'000;
constexpr TimeNs kSec = 1'000'000'000;

TEST(HeadingStore, InterpolatesCircularlyAcrossThePiWrap) {
  HeadingStore s;
  const TimeNs offset = 5 * kSec;  // local = sender + 5 s
  const TimeNs latency = 10 * kMs;
  const TimeNs t0 = 1000 * kSec;
  for (int i = 0; i < 10; ++i) {
    const TimeNs stamp = t0 + i * 33 * kMs;
    ASSERT_EQ(s.add(1, stamp + offset + latency, stamp, wrap_angle(3.0 + 0.05 * i)), AddResult::kOk);
  }
  ASSERT_TRUE(s.offset_estimate_ns(1).has_value());
  EXPECT_EQ(*s.offset_estimate_ns(1), offset + latency);  // assumed_min_latency 0
  for (int i = 0; i < 9; ++i) {
    for (double f : {0.0, 0.25, 0.5, 0.9}) {
      const TimeNs stamp = t0 + i * 33 * kMs + static_cast<TimeNs>(f * 33 * kMs);
      const auto h = s.heading_at(1, stamp + offset + latency);
      ASSERT_TRUE(h.has_value());
      EXPECT_LT(angle_distance(*h, 3.0 + 0.05 * (i + f)), 1e-6) << i << " " << f;
      EXPECT_GT(*h, -kPi);
      EXPECT_LE(*h, kPi);
    }
  }
  // 3.0 + 0.05*3 = 3.15 > pi: the midpoint of 3.10 and 3.15 (wrapped -3.133) is 3.125.
  const auto mid = s.heading_at(1, t0 + 2 * 33 * kMs + 33 * kMs / 2 + offset + latency);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(*mid, 3.125, 1e-6);
}

TEST(HeadingStore, OffsetEstimateWithJitteredLatency) {
  HeadingStoreConfig cfg;
  cfg.assumed_min_latency_ms = 2.0;
  HeadingStore s(cfg);
  std::mt19937 rng(2016);
  std::exponential_distribution<double> jitter_ms(1.0 / 8.0);  // mean 8 ms
  const TimeNs offset = -123'456'789'012LL;  // sender clock far ahead of ours
  const TimeNs min_latency = 2 * kMs;
  TimeNs max_err = 0;
  for (int i = 0; i < 600; ++i) {  // 20 s at 30 Hz
    const TimeNs stamp = 5000 * kSec + i * 33'333'333LL;
    const TimeNs lat = min_latency + static_cast<TimeNs>(jitter_ms(rng) * 1e6);
    s.add(7, stamp + offset + lat, stamp, 0.001 * i);
    if (i >= 30) {  // after one second of data
      const TimeNs err = *s.offset_estimate_ns(7) - offset;
      EXPECT_GE(err, 0);  // min over the window never undercuts the true minimal latency
      max_err = std::max(max_err, err);
    }
  }
  EXPECT_LT(max_err, kMs);  // within 1 ms of the true offset after 1 s
  // The heading at a local time maps back through the estimated offset.
  const TimeNs stamp = 5000 * kSec + 300 * 33'333'333LL;
  const auto h = s.heading_at(7, stamp + offset);
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(*h, 0.3, 0.001 * 1.0 / 33.0 + 1e-9);
}

TEST(HeadingStore, Staleness) {
  HeadingStore s;  // stale_after_ms 500
  EXPECT_TRUE(s.is_stale(3, 0));
  s.add(3, 10 * kSec, 1 * kSec, 0.2);
  EXPECT_FALSE(s.is_stale(3, 10 * kSec + 400 * kMs));
  EXPECT_FALSE(s.is_stale(3, 10 * kSec + 500 * kMs));
  EXPECT_TRUE(s.is_stale(3, 10 * kSec + 501 * kMs));
  s.add(3, 11 * kSec, 2 * kSec, 0.2);
  EXPECT_FALSE(s.is_stale(3, 11 * kSec + 100 * kMs));
  EXPECT_TRUE(s.is_stale(4, 11 * kSec));
}

TEST(HeadingStore, RejectsBadHeadingsAndWraps) {
  HeadingStore s;
  EXPECT_EQ(s.add(1, kSec, kSec, std::numeric_limits<double>::quiet_NaN()), AddResult::kNonFinite);
  EXPECT_EQ(s.add(1, kSec, kSec, std::numeric_limits<double>::infinity()), AddResult::kNonFinite);
  EXPECT_EQ(s.add(1, kSec, kSec, 6.3), AddResult::kOutOfRange);
  EXPECT_EQ(s.add(1, kSec, kSec, -6.3), AddResult::kOutOfRange);
  EXPECT_EQ(s.counters().rejected_non_finite, 2U);
  EXPECT_EQ(s.counters().rejected_out_of_range, 2U);
  EXPECT_TRUE(s.robots().empty());
  EXPECT_EQ(s.add(1, kSec, kSec, 4.0), AddResult::kOk);
  EXPECT_NEAR(*s.heading_at(1, kSec), 4.0 - kTwoPi, 1e-12);
  EXPECT_EQ(s.add(1, kSec + 1, kSec, 1.0), AddResult::kDuplicate);
}

TEST(HeadingStore, GapsAndExtrapolationAreBounded) {
  HeadingStoreConfig cfg;  // max_gap 250 ms, max_extrapolation 100 ms, hold
  HeadingStore s(cfg);
  s.add(1, 0, 0, 0.0);
  s.add(1, 500 * kMs, 500 * kMs, 1.0);  // 500 ms gap: no interpolation
  EXPECT_NEAR(*s.heading_at(1, 50 * kMs), 0.0, 1e-12);    // hold the near end
  EXPECT_FALSE(s.heading_at(1, 250 * kMs).has_value());   // middle of the gap
  EXPECT_NEAR(*s.heading_at(1, 450 * kMs), 1.0, 1e-12);
  EXPECT_NEAR(*s.heading_at(1, 599 * kMs), 1.0, 1e-12);   // hold beyond the newest
  EXPECT_FALSE(s.heading_at(1, 601 * kMs).has_value());
  EXPECT_NEAR(*s.heading_at(1, -100 * kMs), 0.0, 1e-12);  // before the oldest, bounded too
  EXPECT_FALSE(s.heading_at(1, -101 * kMs).has_value());
  EXPECT_FALSE(s.heading_at(2, 0).has_value());

  cfg.extrapolation = Extrapolation::kLinear;
  HeadingStore lin(cfg);
  lin.add(1, 0, 0, 3.0);
  lin.add(1, 100 * kMs, 100 * kMs, -3.0);  // +0.283 rad across the wrap in 100 ms
  const double rate = wrap_angle(-3.0 - 3.0) / 100.0;
  EXPECT_NEAR(*lin.heading_at(1, 150 * kMs), wrap_angle(-3.0 + rate * 50), 1e-9);
  EXPECT_FALSE(lin.heading_at(1, 201 * kMs).has_value());
}

TEST(HeadingStore, OutOfOrderSamplesAreSortedIn) {
  HeadingStore s;
  s.add(1, 100 * kMs, 0, 0.0);
  s.add(1, 200 * kMs, 200 * kMs, 0.2);
  s.add(1, 210 * kMs, 100 * kMs, 0.1);  // late arrival
  EXPECT_EQ(s.counters().out_of_order, 1U);
  EXPECT_EQ(s.size(1), 3U);
  // Offset = min delay = 0 (the 200 ms sample). Query between 100 and 200.
  EXPECT_NEAR(*s.heading_at(1, 150 * kMs), 0.15, 1e-9);
}

TEST(HeadingStore, SenderClockJumpRestartsTheRobot) {
  HeadingStore s;  // clock_jump_ms 1000, clock_jump_samples 3
  TimeNs recv = 100 * kSec;
  for (int i = 0; i < 30; ++i) s.add(1, recv += 33 * kMs, 50 * kSec + i * 33 * kMs, 0.5);
  EXPECT_EQ(*s.offset_estimate_ns(1), 50 * kSec + 33 * kMs);
  // The sender's clock jumps ~50 s back: delays grow by ~50 s.
  EXPECT_EQ(s.add(1, recv += 33 * kMs, 1 * kSec, 0.7), AddResult::kClockSuspect);
  EXPECT_EQ(s.add(1, recv += 33 * kMs, 1 * kSec + 33 * kMs, 0.7), AddResult::kClockSuspect);
  EXPECT_EQ(s.add(1, recv += 33 * kMs, 1 * kSec + 66 * kMs, 0.7), AddResult::kClockReset);
  EXPECT_EQ(s.counters().clock_resets, 1U);
  EXPECT_EQ(s.size(1), 1U);
  EXPECT_EQ(*s.offset_estimate_ns(1), recv - (1 * kSec + 66 * kMs));  // the new clock only
  EXPECT_NEAR(*s.heading_at(1, recv), 0.7, 1e-12);
  // A single late packet (1.5 s delay spike) is held back, not a restart.
  s.add(1, recv += 33 * kMs, 1 * kSec + 99 * kMs, 0.7);
  EXPECT_EQ(s.add(1, recv + 1500 * kMs, 1 * kSec + 132 * kMs, 0.7), AddResult::kClockSuspect);
  EXPECT_EQ(s.add(1, recv + 1510 * kMs, 1 * kSec + 1510 * kMs - 66 * kMs, 0.7), AddResult::kOk);
  EXPECT_EQ(s.counters().clock_resets, 1U);
  // Forward jump (delay drops by far more than clock_jump_ms): immediate restart.
  EXPECT_EQ(s.add(1, recv + 1600 * kMs, 900 * kSec, 0.1), AddResult::kClockReset);
}

TEST(HeadingStore, RobotsAreListedAscending) {
  HeadingStore s;
  s.add(5, 0, 0, 0.0);
  s.add(2, 0, 0, 0.0);
  s.add(9, 0, 0, 0.0);
  EXPECT_EQ(s.robots(), (std::vector<int>{2, 5, 9}));
}

TEST(HeadingStore, ConfigParse) {
  const auto c = parse_heading_store_config(config::Map::load_string(
      "stale_after_ms: 300\nextrapolation: linear\nmax_gap_ms: 100\nclock_jump_samples: 5\n",
      "t.yaml"));
  EXPECT_DOUBLE_EQ(c.stale_after_ms, 300.0);
  EXPECT_EQ(c.extrapolation, Extrapolation::kLinear);
  EXPECT_EQ(c.clock_jump_samples, 5);
  EXPECT_THROW(parse_heading_store_config(config::Map::load_string("extrapolation: cubic\n", "t")),
               config::ConfigError);
  EXPECT_THROW(parse_heading_store_config(config::Map::load_string("stale_after_ms: -1\n", "t")),
               config::ConfigError);
}

// The issue-6 bar's network: 30 Hz, latency uniform in [100, 200] ms, 20 % loss, a 3 s
// outage, the sender's clock 0.8 s ahead. The min-filter estimate D converges to
// offset + L_min (L_min = 100 ms, not observable one-way) within a few seconds and stays there
// through the outage; heading_at(local t) is then the heading sent at local t - L_min, a
// frame 250 ms old is always covered, and
// the stream is stale during the outage only.
TEST(HeadingStore, OffsetEstimateConvergesUnderTheBarNetwork) {
  HeadingStore s;  // shipped defaults: window 10 s, stale 500 ms, gap 250 ms, extrapolation 100 ms
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const TimeNs offset = 800 * kMs;
  const TimeNs t0 = 100 * kSec;
  auto heading = [](TimeNs t) { return wrap_angle(0.3 * to_seconds(t)); };  // turning
  struct Msg {
    TimeNs recv, send;
  };
  std::vector<Msg> msgs;
  for (int i = 0; i < 30 * 20; ++i) {
    const TimeNs send = t0 + i * 33'333'333LL;
    const double t_s = to_seconds(send - t0);
    if (u(rng) < 0.2 || (t_s >= 8.0 && t_s < 11.0)) continue;
    msgs.push_back({send + 100 * kMs + static_cast<TimeNs>(u(rng) * 100e6), send});
  }
  std::sort(msgs.begin(), msgs.end(), [](const Msg& a, const Msg& b) { return a.recv < b.recv; });
  std::size_t next = 0;
  TimeNs max_err_after_3s = 0;
  int covered = 0, frames = 0;
  for (TimeNs now = t0; now < t0 + 20 * kSec; now += 33'333'333LL) {
    while (next < msgs.size() && msgs[next].recv <= now) {
      s.add(1, msgs[next].recv, msgs[next].send + offset, heading(msgs[next].send));
      ++next;
    }
    const double t_s = to_seconds(now - t0);
    if (t_s < 0.5) continue;
    ASSERT_TRUE(s.offset_estimate_ns(1).has_value());
    const TimeNs err = *s.offset_estimate_ns(1) - (100 * kMs - offset);
    EXPECT_GE(err, 0) << t_s;  // never below the true offset + L_min
    if (t_s >= 3.0) max_err_after_3s = std::max(max_err_after_3s, err);
    const bool in_outage = t_s >= 8.7 && t_s < 11.0;  // stale 500 ms + 200 ms latency after 8 s
    if (t_s >= 1.0 && (t_s < 8.0 || t_s >= 11.4)) {
      EXPECT_FALSE(s.is_stale(1, now)) << t_s;
    }
    if (in_outage) {
      EXPECT_TRUE(s.is_stale(1, now)) << t_s;
    }
    // A frame 250 ms old is covered (its broadcast arrived) and maps back through D.
    if (t_s >= 3.0 && !(t_s >= 8.0 && t_s < 11.6)) {
      ++frames;
      const auto h = s.heading_at(1, now - 250 * kMs);
      if (h) {
        ++covered;
        EXPECT_LT(angle_distance(*h, heading(now - 250 * kMs - 100 * kMs)), 0.3 * 0.006)
            << t_s;
      }
    }
  }
  EXPECT_LT(max_err_after_3s, 6 * kMs);
  EXPECT_EQ(covered, frames);
}

}  // namespace
}  // namespace twinsight::net
