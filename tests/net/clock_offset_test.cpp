// net::ClockOffset: the sliding-window minimum delay and the sender-clock jump rule.
#include "twinsight/net/clock_offset.hpp"

#include <gtest/gtest.h>

namespace twinsight::net {
namespace {

constexpr TimeNs kMs = 1'000'000;

TEST(ClockOffset, OffsetIsTheWindowMinimumDelayMinusTheAssumedLatency) {
  ClockOffset c(1000 * kMs, 200 * kMs, 3, 2 * kMs);
  EXPECT_FALSE(c.offset_ns());
  EXPECT_EQ(c.observe(0, 50 * kMs), ClockCheck::kOk);
  EXPECT_EQ(c.observe(10 * kMs, 30 * kMs), ClockCheck::kOk);
  EXPECT_EQ(c.observe(20 * kMs, 40 * kMs), ClockCheck::kOk);
  EXPECT_EQ(*c.offset_ns(), 28 * kMs);
  // The 30 ms sample leaves the 1 s window; 40 ms is the minimum after it.
  EXPECT_EQ(c.observe(1015 * kMs, 60 * kMs), ClockCheck::kOk);
  EXPECT_EQ(*c.offset_ns(), 38 * kMs);
}

TEST(ClockOffset, DelayFarBelowJumpsAtOnceFarAboveOnlyAfterJumpSamples) {
  ClockOffset c(1000 * kMs, 200 * kMs, 3, 0);
  ASSERT_EQ(c.observe(0, 50 * kMs), ClockCheck::kOk);
  EXPECT_EQ(c.observe(1 * kMs, 500 * kMs), ClockCheck::kSuspect);
  EXPECT_EQ(c.observe(2 * kMs, 500 * kMs), ClockCheck::kSuspect);
  EXPECT_EQ(*c.offset_ns(), 50 * kMs) << "suspect delays are not taken";
  EXPECT_EQ(c.observe(3 * kMs, 500 * kMs), ClockCheck::kJumped);
  EXPECT_EQ(*c.offset_ns(), 500 * kMs);
  EXPECT_EQ(c.observe(4 * kMs, 100 * kMs), ClockCheck::kJumped) << "far below: at once";
  EXPECT_EQ(*c.offset_ns(), 100 * kMs);
  c.clear();
  EXPECT_TRUE(c.empty());
}

}  // namespace
}  // namespace twinsight::net
