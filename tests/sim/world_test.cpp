#include "twinsight/sim/world.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "twinsight/core/angle.hpp"
#include "twinsight/sim/motion.hpp"
#include "twinsight/sim/sequence_writer.hpp"

namespace twinsight::sim {
namespace {

Scenario from_yaml(const std::string& text) {
  return parse_scenario(config::Map::load_string(text, "test.yaml"));
}

WorldOptions small() {
  WorldOptions o;
  o.width_px = 320;
  o.height_px = 180;
  return o;
}

std::uint64_t fnv(const std::string& s, std::uint64_t h = 1469598103934665603ULL) {
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

// gt.csv and headings.csv content of the first `frames` frames, hashed.
std::uint64_t truth_hash(const Scenario& s, std::uint64_t seed, int frames) {
  World w(s, seed, small());
  std::uint64_t h = 1469598103934665603ULL;
  for (int i = 0; i < frames; ++i) {
    const SimFrame f = w.step();
    for (const auto& r : f.robots) h = fnv(gt_row(f.index, r) + "\n", h);
    for (const auto& m : f.headings) {
      std::ostringstream o;
      o << m.robot_id << ',' << m.send_stamp_ns << ',' << m.recv_stamp_ns << ','
        << m.sender_stamp_ns << ',' << m.heading_rad << ',' << m.lost << '\n';
      h = fnv(o.str(), h);
    }
  }
  return h;
}

const char* kTwoInLine = R"(
camera: {x_m: -4.0, y_m: 0.0, height_m: 1.0, pitch_deg: 18}
effects: {noise_sigma: 0}
scene: {people: 0, tables: 0, ball: false, goals: false}
robots:
  - {id: 1, x_m: -1.5, y_m: 0.0, heading_deg: 180}
  - {id: 2, x_m: -2.6, y_m: 0.05, heading_deg: 90}
)";

const char* kOneRobot = R"(
camera: {x_m: -4.0, y_m: 0.0, height_m: 1.0, pitch_deg: 18}
effects: {noise_sigma: 0}
scene: {people: 0, tables: 0, ball: false, goals: false}
robots:
  - {id: 1, x_m: -1.5, y_m: 0.0, heading_deg: 180}
)";

TEST(World, SameSeedSameTruthTwice) {
  const Scenario s =
      load_scenario(std::string(TWINSIGHT_SOURCE_DIR) + "/config/scenarios/crossing.yaml");
  const std::uint64_t a = truth_hash(s, 7, 12);
  const std::uint64_t b = truth_hash(s, 7, 12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, truth_hash(s, 8, 12));  // the seed matters
}

TEST(World, SameSeedSameGtFileTwice) {
  const Scenario s =
      load_scenario(std::string(TWINSIGHT_SOURCE_DIR) + "/config/scenarios/dense.yaml");
  std::string content[2];
  for (int run = 0; run < 2; ++run) {
    const std::string dir =
        std::string(TWINSIGHT_BINARY_DIR) + "/sim_test_seq_" + std::to_string(run);
    std::filesystem::remove_all(dir);
    {
      World w(s, 99, small());
      SequenceWriter writer(dir, w, 99, SequenceWriterOptions{1, false, ""});
      for (int i = 0; i < 8; ++i) writer.write(w.step());
    }
    std::ifstream in(dir + "/gt.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    content[run] = ss.str();
    std::filesystem::remove_all(dir);
  }
  EXPECT_GT(content[0].size(), 100U);
  EXPECT_EQ(fnv(content[0]), fnv(content[1]));
}

TEST(World, VisibleBoxContainsFootPixel) {
  const Scenario s =
      load_scenario(std::string(TWINSIGHT_SOURCE_DIR) + "/config/scenarios/dense.yaml");
  World w(s, 3, small());
  int checked = 0;
  for (int i = 0; i < 10; ++i) {
    const SimFrame f = w.step();
    ASSERT_EQ(f.robots.size(), 6U);
    for (const auto& r : f.robots) {
      if (r.visible_fraction <= 0.0) {
        EXPECT_EQ(r.box.area(), 0);
        continue;
      }
      ++checked;
      EXPECT_GE(r.foot_px.x, static_cast<float>(r.box.x));
      EXPECT_LE(r.foot_px.x, static_cast<float>(r.box.x + r.box.width - 1));
      EXPECT_EQ(r.foot_px.y, static_cast<float>(r.box.y + r.box.height - 1));
      EXPECT_LE(r.visible_fraction, 1.0);
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(World, VisibleFractionDropsWhenOccluded) {
  World alone(from_yaml(kOneRobot), 1, small());
  const SimFrame a = alone.step();
  ASSERT_EQ(a.robots.size(), 1U);
  EXPECT_NEAR(a.robots[0].visible_fraction, 1.0, 1e-9);
  World both(from_yaml(kTwoInLine), 1, small());
  const SimFrame b = both.step();
  ASSERT_EQ(b.robots.size(), 2U);
  EXPECT_LT(b.robots[0].visible_fraction, 0.75);  // robot 1 stands behind robot 2
  EXPECT_GT(b.robots[0].visible_fraction, 0.0);
  EXPECT_NEAR(b.robots[1].visible_fraction, 1.0, 1e-9);
  // The unoccluded pixel count does not depend on the occluder.
  EXPECT_NEAR(b.robots[0].alone_px, a.robots[0].alone_px, a.robots[0].alone_px * 0.02);
  // Ground truth in the observer frame: robot 1 is 2.5 m ahead, facing the camera.
  EXPECT_NEAR(b.robots[0].ground_x_m, 2.5, 1e-6);
  EXPECT_NEAR(std::abs(b.robots[0].rel_heading_rad), kPi, 1e-6);
}

TEST(World, FootPixelNearProjectedGroundPoint) {
  World w(from_yaml(kOneRobot), 1, small());
  const SimFrame f = w.step();
  float u = 0, v = 0, z = 0;
  ASSERT_TRUE(w.camera().project(Eigen::Vector3f(-1.5F, 0.0F, 0.0F), u, v, z));
  EXPECT_NEAR(f.robots[0].foot_px.x, u, 6.0F);
  EXPECT_NEAR(f.robots[0].foot_px.y, v, 6.0F);
}

TEST(World, RefereeOccludesRobot) {
  const char* text = R"(
camera: {x_m: -4.0, y_m: 0.0, height_m: 1.0, pitch_deg: 18}
effects: {noise_sigma: 0}
scene:
  people: 0
  tables: 0
  ball: false
  referee: {enabled: true, path_m: [-2.8, 0.0, -2.8, 0.1], start_s: 0, speed_mps: 1.0}
robots:
  - {id: 1, x_m: -1.5, y_m: 0.0, heading_deg: 180}
)";
  World w(from_yaml(text), 1, small());
  const SimFrame f = w.step();
  EXPECT_LT(f.robots[0].visible_fraction, 0.3);
}

TEST(World, HeadingBroadcastsAt30Hz) {
  const Scenario s = from_yaml(R"(
duration_s: 4
network: {rate_hz: 30, loss_prob: 0.0, burst_enter_prob: 0.0, clock_offset_max_ms: 500}
scene: {people: 0, tables: 0}
robots:
  - {id: 4, x_m: -1.5, y_m: 0.0}
)");
  World w(s, 5, small());
  std::vector<HeadingMessage> all;
  while (!w.done()) {
    const SimFrame f = w.step();
    all.insert(all.end(), f.headings.begin(), f.headings.end());
  }
  EXPECT_NEAR(static_cast<double>(all.size()), 4.0 * 30.0, 3.0);
  for (const auto& m : all) {
    EXPECT_EQ(m.robot_id, 4);
    EXPECT_FALSE(m.lost);
    EXPECT_GE(m.recv_stamp_ns, m.send_stamp_ns);
    EXPECT_EQ(m.sender_stamp_ns - m.send_stamp_ns,
              all.front().sender_stamp_ns - all.front().send_stamp_ns);
    EXPECT_LT(angle_distance(m.heading_rad, 0.0), deg_to_rad(30.0));
  }
}

TEST(Headings, OutagesAndBurstsLoseMessages) {
  NetworkConfig c;
  c.loss_prob = 0.0;
  c.burst_enter_prob = 0.0;
  c.outage_rate_per_min = 6.0;
  c.outage_min_s = 2.0;
  c.outage_max_s = 3.0;
  HeadingChannel ch(1, c, 42, 0);
  std::vector<HeadingMessage> out;
  ch.generate(-1, from_seconds(120.0), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, out);
  int longest = 0, run = 0, lost = 0;
  for (const auto& m : out) {
    run = m.lost ? run + 1 : 0;
    lost += m.lost ? 1 : 0;
    longest = std::max(longest, run);
  }
  EXPECT_GE(longest, 2 * 30 - 2);  // an outage of 2 s or more
  EXPECT_GT(lost, 200);
  EXPECT_LT(lost, static_cast<int>(out.size()) / 2);
  NetworkConfig g;
  g.loss_prob = 0.0;
  g.burst_enter_prob = 0.05;
  g.burst_exit_prob = 0.2;
  g.burst_loss_prob = 1.0;
  HeadingChannel gc(1, g, 43, 0);
  out.clear();
  gc.generate(-1, from_seconds(60.0), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, out);
  lost = 0;
  for (const auto& m : out) lost += m.lost ? 1 : 0;
  // Stationary loss of the Gilbert-Elliott chain: 0.05 / (0.05 + 0.2) = 20 %.
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(out.size()), 0.2, 0.07);
}

TEST(Motion, FallsAndGetsUp) {
  RobotConfig rc;
  ActionConfig fall;
  fall.type = ActionType::kFall;
  fall.lie_s = 2.0;
  rc.script = {fall};
  RobotBehaviour b(rc, 1);
  bool was_fallen = false;
  for (int i = 0; i < 30 * 2; ++i) {
    b.step(1.0 / 30.0);
    was_fallen = was_fallen || b.state().fallen();
  }
  EXPECT_TRUE(was_fallen);
  for (int i = 0; i < 30 * 5; ++i) b.step(1.0 / 30.0);
  EXPECT_FALSE(b.state().fallen());
  EXPECT_EQ(b.state().mode, MotionMode::kStand);
}

TEST(Motion, WalkToReachesTarget) {
  RobotConfig rc;
  ActionConfig go;
  go.type = ActionType::kWalkTo;
  go.x_m = 1.0;
  go.y_m = 1.0;
  go.speed_mps = 0.25;
  rc.script = {go};
  RobotBehaviour b(rc, 1);
  for (int i = 0; i < 30 * 20; ++i) b.step(1.0 / 30.0);
  EXPECT_NEAR(b.state().x_m, 1.0, 0.08);
  EXPECT_NEAR(b.state().y_m, 1.0, 0.08);
}

}  // namespace
}  // namespace twinsight::sim
