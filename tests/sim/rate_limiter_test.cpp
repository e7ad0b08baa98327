// The NimbRo sender's rate limiter in the network model: the rule, the one-topic state, the
// channel behind it (network.sender_rate_limit_hz) and the randomized draw of it
// (random.sender_rate_limit_prob), which leaves every existing seed's draw as it was.
#include "twinsight/sim/rate_limiter.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "twinsight/sim/headings.hpp"
#include "twinsight/sim/random_scenario.hpp"
#include "twinsight/sim/scenario.hpp"

namespace twinsight::sim {
namespace {

constexpr TimeNs kMs = 1'000'000;

TEST(RateLimitVerdict, DropsOnlyWhatComesSoonerThanTheIntervalAfterASentMessage) {
  const TimeNs interval = 33 * kMs;
  EXPECT_EQ(rate_limit_verdict(false, 0, 5 * kMs, interval), RateVerdict::kSend);  // the first
  EXPECT_EQ(rate_limit_verdict(true, 100 * kMs, 132 * kMs, interval), RateVerdict::kDrop);
  EXPECT_EQ(rate_limit_verdict(true, 100 * kMs, 133 * kMs, interval), RateVerdict::kSend);
  EXPECT_EQ(rate_limit_verdict(true, 100 * kMs, 200 * kMs, interval), RateVerdict::kSend);
  EXPECT_EQ(rate_limit_verdict(true, 100 * kMs, 100 * kMs, 0), RateVerdict::kSend);  // off
}

TEST(SenderRateLimiter, MeasuresFromTheLastSentMessageNotTheLastOffered) {
  SenderRateLimiter l(30.0);  // 33.3 ms
  ASSERT_TRUE(l.enabled());
  std::vector<RateVerdict> got;
  for (const TimeNs t : {0 * kMs, 20 * kMs, 40 * kMs, 60 * kMs, 80 * kMs})
    got.push_back(l.offer(t));
  // 40 ms is 20 ms after the dropped 20 ms message but 40 ms after the sent 0 ms one: sent.
  EXPECT_EQ(got,
            (std::vector<RateVerdict>{RateVerdict::kSend, RateVerdict::kDrop, RateVerdict::kSend,
                                      RateVerdict::kDrop, RateVerdict::kSend}));
  EXPECT_EQ(l.sent(), 3U);
  EXPECT_EQ(l.dropped(), 2U);
}

TEST(SenderRateLimiter, ZeroRateIsOff) {
  SenderRateLimiter l(0.0);
  EXPECT_FALSE(l.enabled());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(l.offer(i * kMs), RateVerdict::kSend);
  EXPECT_EQ(l.dropped(), 0U);
}

std::vector<HeadingMessage> run_channel(const NetworkConfig& c, double seconds,
                                        std::uint64_t* dropped = nullptr) {
  HeadingChannel ch(3, c, 99, 0);
  std::vector<HeadingMessage> out;
  ch.generate(-1, from_seconds(seconds), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, out);
  if (dropped != nullptr) *dropped = ch.rate_limiter().dropped();
  return out;
}

// A 30 Hz topic (+-1 ms send jitter) behind `rate: 30`: about half the intervals come short
// of 1/30 s, each such message is held back and the next one is sent.
TEST(NetworkModel, RateLimiterAtTheTopicRatePassesAboutTwoThirds) {
  NetworkConfig plain;
  plain.loss_prob = 0.1;
  NetworkConfig limited = plain;
  limited.sender_rate_limit_hz = 30.0;
  std::uint64_t dropped = 0;
  const auto all = run_channel(plain, 600.0);
  const auto sent = run_channel(limited, 600.0, &dropped);
  ASSERT_GT(all.size(), 17000U);
  EXPECT_EQ(sent.size() + dropped, all.size());
  const double pass = static_cast<double>(sent.size()) / static_cast<double>(all.size());
  std::printf("30 Hz topic at rate 30: %zu of %zu sent (%.1f %%)\n", sent.size(), all.size(),
              100.0 * pass);
  EXPECT_GT(pass, 0.55);
  EXPECT_LT(pass, 0.75);
  // Every sent message is at least 1/30 s after the previous sent one; the sent messages are
  // those of the unlimited channel, draw for draw (stamps, heading, loss).
  std::size_t j = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(sent[i].send_stamp_ns - sent[i - 1].send_stamp_ns, from_seconds(1.0 / 30.0));
    }
    while (j < all.size() && all[j].send_stamp_ns != sent[i].send_stamp_ns) ++j;
    ASSERT_LT(j, all.size()) << "message " << i << " is not one of the unlimited channel's";
    EXPECT_EQ(sent[i].recv_stamp_ns, all[j].recv_stamp_ns);
    EXPECT_EQ(sent[i].heading_rad, all[j].heading_rad);
    EXPECT_EQ(sent[i].lost, all[j].lost);
  }
}

TEST(NetworkModel, RateLimiterBelowTheTopicRateHoldsTheRateDown) {
  NetworkConfig c;
  c.loss_prob = 0.0;
  c.burst_enter_prob = 0.0;
  c.sender_rate_limit_hz = 10.0;
  const auto sent = run_channel(c, 60.0);
  // 30 Hz offered, at most one per 100 ms sent: the third message after a sent one comes
  // short of 100 ms half the time and the fourth goes, so the limiter holds the rate between
  // 30/4 and 10 Hz, not at 10.
  const double hz = static_cast<double>(sent.size()) / 60.0;
  std::printf("30 Hz topic at rate 10: %.2f Hz sent\n", hz);
  EXPECT_LE(hz, 10.0);
  EXPECT_GE(hz, 7.5);
  for (std::size_t i = 1; i < sent.size(); ++i) {
    EXPECT_GE(sent[i].send_stamp_ns - sent[i - 1].send_stamp_ns, from_seconds(0.1));
  }
}

TEST(ScenarioKeys, SenderRateLimitIsReadDefaultsOffAndIsRangeChecked) {
  const std::string robots = "robots: [{id: 1, x_m: 1, y_m: 0, heading_deg: 0}]\n";
  EXPECT_EQ(parse_scenario(config::Map::load_string(robots, "a.yaml")).network.sender_rate_limit_hz,
            0.0);
  EXPECT_EQ(parse_scenario(config::Map::load_string(
                               "network: {sender_rate_limit_hz: 30}\n" + robots, "b.yaml"))
                .network.sender_rate_limit_hz,
            30.0);
  try {
    (void)parse_scenario(
        config::Map::load_string("network: {sender_rate_limit_hz: -1}\n" + robots, "bad.yaml"));
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("network.sender_rate_limit_hz"), std::string::npos) << what;
  }
}

/// 64-bit FNV-1a of the text: a fixed digest of the draws (std::hash is not fixed).
std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ULL) {
  for (const unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

// The draws of every seed range in use (docs/evaluation.md) are those made before the key
// existed: the digest of their YAML is pinned.
TEST(RandomScenario, DefaultDrawsAreUnchangedByTheRateLimiterKey) {
  const RandomRanges r;
  ASSERT_EQ(r.sender_rate_limit_prob, 0.0);
  std::uint64_t h = 1469598103934665603ULL;
  for (const std::uint64_t base : {1ULL, 100000ULL, 200000ULL, 900000ULL}) {
    for (std::uint64_t seed = base; seed < base + 40; ++seed) {
      const std::string yaml = draw_random_scenario_yaml(r, seed, ScenarioUse::kEval);
      EXPECT_EQ(yaml.find("sender_rate_limit_hz"), std::string::npos) << seed;
      h = fnv1a(yaml, h);
    }
  }
  EXPECT_EQ(h, 590368069490870870ULL) << "digest " << h;
}

// With the key set, a draw gains the limiter line or not, and nothing else changes.
TEST(RandomScenario, RateLimiterShareAddsOnlyItsLine) {
  const RandomRanges plain;
  RandomRanges share = plain;
  share.sender_rate_limit_prob = 0.5;
  const std::string line = "  sender_rate_limit_hz: 30\n";
  int with = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::string yaml = draw_random_scenario_yaml(share, seed, ScenarioUse::kEval);
    const std::size_t at = yaml.find(line);
    if (at != std::string::npos) {
      ++with;
      EXPECT_EQ(draw_random_scenario(share, seed, ScenarioUse::kEval)
                    .scenario.network.sender_rate_limit_hz,
                30.0);
      yaml.erase(at, line.size());
    }
    EXPECT_EQ(yaml, draw_random_scenario_yaml(plain, seed, ScenarioUse::kEval)) << seed;
  }
  EXPECT_GT(with, 70);
  EXPECT_LT(with, 130);
}

TEST(RandomScenario, RateLimiterShareKeyIsRangeChecked) {
  EXPECT_EQ(
      parse_random_ranges(config::Map::load_string("sender_rate_limit_prob: 0.25\n", "r.yaml"))
          .sender_rate_limit_prob,
      0.25);
  EXPECT_THROW(
      (void)parse_random_ranges(config::Map::load_string("sender_rate_limit_prob: 2\n", "r.yaml")),
      config::ConfigError);
}

}  // namespace
}  // namespace twinsight::sim
