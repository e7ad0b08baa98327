#include "twinsight/net/stream_rate.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace twinsight::net {
namespace {

constexpr TimeNs kMs = 1'000'000;
constexpr TimeNs kS = 1'000'000'000;

TEST(WindowRate, CountsStampsInsideTheWindowOverItsLength) {
  std::vector<TimeNs> v;
  for (int i = 0; i <= 100; ++i) v.push_back(10 * kS + i * 100 * kMs);  // 10 Hz, 10 s .. 20 s
  // Window (18 s, 20 s]: 20 stamps over 2 s.
  EXPECT_DOUBLE_EQ(window_rate_hz(v, 10 * kS, 20 * kS, 2 * kS), 10.0);
  // Half a second after the last stamp: (18.5, 20.5] holds 15.
  EXPECT_DOUBLE_EQ(window_rate_hz(v, 10 * kS, 20 * kS + 500 * kMs, 2 * kS), 7.5);
  // Long after: nothing in the window.
  EXPECT_DOUBLE_EQ(window_rate_hz(v, 10 * kS, 30 * kS, 2 * kS), 0.0);
}

TEST(WindowRate, AYoungStreamReadsItsRateFromItsFirstStamp) {
  const std::vector<TimeNs> v = {1 * kS, 1 * kS + 50 * kMs, 1 * kS + 100 * kMs};
  // Since the first stamp (1 s): two intervals of 50 ms -> 20 Hz, not 3 / 2 s.
  EXPECT_DOUBLE_EQ(window_rate_hz(v, 1 * kS, 1 * kS + 100 * kMs, 2 * kS), 20.0);
  // One stamp alone has no rate; no time since `since` has none either.
  EXPECT_DOUBLE_EQ(window_rate_hz(std::vector<TimeNs>{kS}, kS, kS, 2 * kS), 0.0);
  EXPECT_DOUBLE_EQ(window_rate_hz({}, 0, 5 * kS, 2 * kS), 0.0);
}

TEST(StreamState, NeverFreshStaleByTheThreshold) {
  EXPECT_EQ(stream_state(0, 5 * kS, 500.0), StreamState::kNeverHeard);
  EXPECT_EQ(stream_state(5 * kS, 5 * kS + 500 * kMs, 500.0), StreamState::kFresh);
  EXPECT_EQ(stream_state(5 * kS, 5 * kS + 501 * kMs, 500.0), StreamState::kStale);
  EXPECT_STREQ(to_string(StreamState::kStale), "stale");
}

TEST(StreamWindow, RateAgeAndStateFromArrivals) {
  constexpr TimeNs kPeriod = 33'333'333;
  StreamWindow w(2 * kS, 4096);
  EXPECT_EQ(w.at(7, kS, 500.0).state, StreamState::kNeverHeard);
  for (int i = 0; i <= 90; ++i) w.add(kS + i * kPeriod);  // 30 Hz for 3 s
  const TimeNs last = kS + 90 * kPeriod;
  HeadingStream h = w.at(7, last + 20 * kMs, 500.0);
  EXPECT_EQ(h.robot_id, 7);
  EXPECT_EQ(h.state, StreamState::kFresh);
  EXPECT_EQ(h.headings, 91U);
  EXPECT_NEAR(h.age_ms, 20.0, 1e-9);
  EXPECT_NEAR(h.rate_hz, 30.0, 0.6);  // 59 or 60 stamps in the 2 s window
  h = w.at(7, last + 1500 * kMs, 500.0);
  EXPECT_EQ(h.state, StreamState::kStale);
  EXPECT_NEAR(h.age_ms, 1500.0, 1e-9);
  EXPECT_NEAR(h.rate_hz, 7.5, 0.6);  // 0.5 s of the window still holds 15 stamps
}

TEST(StreamWindow, TheStampCapKeepsTheRateExact) {
  StreamWindow w(2 * kS, 100);
  for (int i = 1; i <= 1000; ++i) w.add(kS + i * kMs);  // 1 kHz for 1 s, only 100 kept
  const HeadingStream h = w.at(1, 2 * kS, 500.0);
  EXPECT_DOUBLE_EQ(h.rate_hz, 1000.0);  // the 100 kept stamps after the last let go, over 100 ms
  EXPECT_EQ(h.headings, 1000U);
}

}  // namespace
}  // namespace twinsight::net
