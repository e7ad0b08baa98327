#include "twinsight/sim/random_scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "twinsight/core/angle.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::sim {
namespace {

WorldOptions small() {
  WorldOptions o;
  o.width_px = 320;
  o.height_px = 180;
  return o;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(TWINSIGHT_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(RandomScenario, SameSeedSameYamlOtherSeedOther) {
  const RandomRanges r;
  EXPECT_EQ(draw_random_scenario_yaml(r, 900001, ScenarioUse::kEval),
            draw_random_scenario_yaml(r, 900001, ScenarioUse::kEval));
  EXPECT_NE(draw_random_scenario_yaml(r, 900001, ScenarioUse::kEval),
            draw_random_scenario_yaml(r, 900002, ScenarioUse::kEval));
}

TEST(RandomScenario, DrawsStayInsideTheDocumentedRanges) {
  const RandomRanges r;
  std::set<int> robot_counts;
  int with_opponents = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const Scenario s = draw_random_scenario(r, seed, ScenarioUse::kEval).scenario;
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_GE(s.observer.cam_height_m, 0.6 - 1e-9);
    EXPECT_LE(s.observer.cam_height_m, 1.5 + 1e-9);
    EXPECT_GE(rad_to_deg(s.observer.cam_pitch_rad), 8.0 - 0.06);
    EXPECT_LE(rad_to_deg(s.observer.cam_pitch_rad), 32.0 + 0.06);
    EXPECT_LE(std::abs(rad_to_deg(s.observer.cam_roll_rad)), 3.0 + 0.006);
    const double hfov = rad_to_deg(2 * std::atan(s.intrinsics.width_px / 2.0 / s.intrinsics.fx_px));
    EXPECT_GE(hfov, 70.0 - 0.1);
    EXPECT_LE(hfov, 110.0 + 0.1);
    EXPECT_GE(s.lighting.intensity, 0.5 - 1e-9);
    EXPECT_LE(s.lighting.intensity, 1.4 + 1e-9);
    EXPECT_LE(s.network.loss_prob, 0.3 + 1e-9);
    EXPECT_LE(s.network.latency_ms, 250.0 + 1e-9);
    ASSERT_GE(s.robots.size(), 1U);
    ASSERT_LE(s.robots.size(), 6U);
    robot_counts.insert(static_cast<int>(s.robots.size()));
    int opponents = 0;
    for (const auto& rc : s.robots) opponents += rc.team == RobotTeam::kOpponent ? 1 : 0;
    EXPECT_LT(opponents, static_cast<int>(s.robots.size()));  // at least one teammate
    with_opponents += opponents > 0 ? 1 : 0;
  }
  EXPECT_EQ(robot_counts, (std::set<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_GT(with_opponents, 50);
}

TEST(RandomScenario, RandomBlockNarrowsTheRanges) {
  const std::string path = write_temp("random_block_test.yaml",
                                      "name: six\nuse: train\nrandom: {robots: [6, 6], opponents: "
                                      "[0, 0], camera_height_m: [1.4, 1.4]}\n");
  ASSERT_TRUE(is_random_scenario_file(path));
  ScenarioUse use = ScenarioUse::kEval;
  const RandomRanges r = load_random_ranges(path, use);
  EXPECT_EQ(use, ScenarioUse::kTrain);
  const Scenario s = draw_random_scenario(r, 7, use).scenario;
  EXPECT_EQ(s.robots.size(), 6U);
  for (const auto& rc : s.robots) EXPECT_EQ(rc.team, RobotTeam::kOwn);
  EXPECT_NEAR(s.observer.cam_height_m, 1.4, 1e-9);
}

TEST(RandomScenario, BadRangeNamesFileAndKey) {
  const std::string path =
      write_temp("random_bad_test.yaml", "random: {camera_pitch_deg: [30, 10]}\n");
  ScenarioUse use = ScenarioUse::kEval;
  try {
    (void)load_random_ranges(path, use);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("random.camera_pitch_deg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("random_bad_test.yaml"), std::string::npos) << e.what();
  }
}

// The YAML a draw writes beside its sequence renders the same world again.
TEST(RandomScenario, WrittenYamlRendersTheSameFrames) {
  const RandomRanges r;
  const std::string path =
      write_temp("random_roundtrip.yaml", draw_random_scenario_yaml(r, 123, ScenarioUse::kEval));
  World a(draw_random_scenario(r, 123, ScenarioUse::kEval).scenario, 123, small());
  World b(load_scenario(path), 123, small());
  for (int i = 0; i < 3; ++i) {
    const SimFrame fa = a.step(), fb = b.step();
    ASSERT_EQ(cv::norm(fa.bgr, fb.bgr, cv::NORM_INF), 0.0) << "frame " << i;
    ASSERT_EQ(fa.robots.size(), fb.robots.size());
    for (std::size_t k = 0; k < fa.robots.size(); ++k)
      EXPECT_EQ(fa.robots[k].box, fb.robots[k].box);
  }
}

Scenario two_robots(const std::string& team2) {
  return parse_scenario(
      config::Map::load_string("camera: {x_m: -3, height_m: 1.0, pitch_deg: 18}\n"
                               "robots:\n"
                               "  - {id: 1, x_m: 0.0, y_m: 0.6, heading_deg: 90}\n"
                               "  - {id: 2, team: " +
                                   team2 + ", x_m: 0.0, y_m: -0.6, heading_deg: 90}\n",
                               "two.yaml"));
}

TEST(Opponents, SendNoHeadings) {
  World w(two_robots("opponent"), 5, small());
  std::set<int> senders;
  for (int i = 0; i < 20; ++i) {
    for (const auto& h : w.skip().headings) senders.insert(h.robot_id);
  }
  EXPECT_EQ(senders, (std::set<int>{1}));
}

TEST(Opponents, WearTheMarkerAndKeepTheirShape) {
  World own(two_robots("own"), 5, small()), opp(two_robots("opponent"), 5, small());
  const SimFrame a = own.step(), b = opp.step();
  ASSERT_EQ(a.robots.size(), 2U);
  EXPECT_EQ(a.robots[1].box, b.robots[1].box);  // same body, same truth
  const cv::Rect box = b.robots[1].box;
  ASSERT_GT(box.area(), 0);
  EXPECT_GT(cv::norm(a.bgr(box), b.bgr(box), cv::NORM_L1), 0.0);  // the marker differs
}

TEST(SceneKeys, CarpetAndLinesChangeTheRender) {
  const std::string base = "camera: {x_m: -3, height_m: 1.0, pitch_deg: 18}\nrobots: [{id: 1}]\n";
  auto render = [](const std::string& yaml) {
    World w(parse_scenario(config::Map::load_string(yaml, "s.yaml")), 3, small());
    return w.step().bgr;
  };
  const cv::Mat plain = render(base);
  EXPECT_EQ(cv::norm(plain, render(base), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(plain, render(base + "scene: {grass_saturation: 0.5}\n"), cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(plain, render(base + "scene: {line_width_m: 0.12}\n"), cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(plain, render(base + "scene: {carpet_texture: 2.0}\n"), cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace twinsight::sim
