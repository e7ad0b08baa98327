// The broadcast network model's scripted outages and uniform jitter (HeadingChannel) and
// their scenario keys (network.outages, network.jitter_distribution).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "twinsight/sim/headings.hpp"
#include "twinsight/sim/scenario.hpp"

namespace twinsight::sim {
namespace {

std::vector<HeadingMessage> run_channel(int robot_id, const NetworkConfig& c, TimeNs start_ns,
                                        double seconds) {
  HeadingChannel ch(robot_id, c, 1234, start_ns);
  std::vector<HeadingMessage> out;
  ch.generate(start_ns - 1, start_ns + from_seconds(seconds), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, out);
  return out;
}

TEST(NetworkModel, ScriptedOutageLosesEveryMessageOfTheListedRobotsInTheWindow) {
  NetworkConfig c;
  c.loss_prob = 0.0;
  c.burst_enter_prob = 0.0;
  c.outages = {{4.0, 3.0, {2}}};
  const TimeNs start = from_seconds(100.0);
  for (const int id : {1, 2}) {
    const std::vector<HeadingMessage> out = run_channel(id, c, start, 10.0);
    ASSERT_GT(out.size(), 250U);
    int lost = 0;
    for (const auto& m : out) {
      const double t = to_seconds(m.send_stamp_ns - start);
      const bool in_window = t >= 4.0 && t < 7.0;
      EXPECT_EQ(m.lost, id == 2 && in_window) << "robot " << id << " t " << t;
      lost += m.lost ? 1 : 0;
    }
    EXPECT_NEAR(lost, id == 2 ? 90 : 0, 1) << "3 s at 30 Hz";
  }
}

TEST(NetworkModel, ScriptedOutageWithoutIdsHitsAllRobotsAndKeepsTheRandomStream) {
  NetworkConfig plain;
  plain.loss_prob = 0.2;
  NetworkConfig scripted = plain;
  scripted.outages = {{2.0, 3.0, {}}};
  for (const int id : {1, 5}) {
    const auto a = run_channel(id, plain, 0, 8.0);
    const auto b = run_channel(id, scripted, 0, 8.0);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double t = to_seconds(a[i].send_stamp_ns);
      EXPECT_EQ(a[i].send_stamp_ns, b[i].send_stamp_ns);
      EXPECT_EQ(a[i].recv_stamp_ns, b[i].recv_stamp_ns);
      EXPECT_EQ(a[i].heading_rad, b[i].heading_rad);
      EXPECT_EQ(b[i].lost, a[i].lost || (t >= 2.0 && t < 5.0)) << t;
    }
  }
}

TEST(NetworkModel, UniformJitterStaysWithinLatencyPlusMinusJitter) {
  NetworkConfig c;
  c.latency_ms = 150.0;
  c.jitter_ms = 50.0;
  c.jitter_distribution = JitterDistribution::kUniform;
  const auto out = run_channel(1, c, 0, 60.0);
  double lo = 1e9, hi = -1e9, sum = 0.0;
  for (const auto& m : out) {
    const double lat_ms = to_seconds(m.recv_stamp_ns - m.send_stamp_ns) * 1e3;
    lo = std::min(lo, lat_ms);
    hi = std::max(hi, lat_ms);
    sum += lat_ms;
  }
  EXPECT_GE(lo, 100.0 - 1e-6);
  EXPECT_LE(hi, 200.0 + 1e-6);
  EXPECT_LT(lo, 102.0);
  EXPECT_GT(hi, 198.0);
  EXPECT_NEAR(sum / static_cast<double>(out.size()), 150.0, 3.0);
}

TEST(NetworkModel, ScenarioKeysParseAndAreChecked) {
  const std::string base = "robots:\n  - {id: 1}\n";
  const Scenario s = parse_scenario(config::Map::load_string(
      base +
          "network: {jitter_distribution: uniform, outages: [{start_s: 6, duration_s: 3},"
          " {start_s: 1, duration_s: 0.5, robot_ids: [1, 3]}]}\n",
      "net.yaml"));
  EXPECT_EQ(s.network.jitter_distribution, JitterDistribution::kUniform);
  ASSERT_EQ(s.network.outages.size(), 2U);
  EXPECT_EQ(s.network.outages[0].start_s, 6.0);
  EXPECT_EQ(s.network.outages[0].duration_s, 3.0);
  EXPECT_TRUE(s.network.outages[0].robot_ids.empty());
  EXPECT_EQ(s.network.outages[1].robot_ids, (std::vector<int>{1, 3}));
  const Scenario d = parse_scenario(config::Map::load_string(base, "default.yaml"));
  EXPECT_EQ(d.network.jitter_distribution, JitterDistribution::kHalfNormal);
  EXPECT_TRUE(d.network.outages.empty());
  auto error_of = [&](const std::string& net) -> std::string {
    try {
      (void)parse_scenario(config::Map::load_string(base + net, "broken.yaml"));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  std::string e = error_of("network: {jitter_distribution: gauss}\n");
  EXPECT_NE(e.find("network.jitter_distribution"), std::string::npos) << e;
  e = error_of("network: {outages: [{start_s: -1, duration_s: 3}]}\n");
  EXPECT_NE(e.find("network.outages[0].start_s"), std::string::npos) << e;
  e = error_of("network: {outages: [{start_s: 1, length_s: 3}]}\n");
  EXPECT_NE(e.find("network.outages[0].length_s"), std::string::npos) << e;
  e = error_of("network: {outages: [{start_s: 1, robot_ids: [1.5]}]}\n");
  EXPECT_NE(e.find("network.outages[0].robot_ids"), std::string::npos) << e;
}

}  // namespace
}  // namespace twinsight::sim
