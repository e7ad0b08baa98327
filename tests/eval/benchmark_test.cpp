#include "twinsight/eval/benchmark.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "eval/scorer_fixtures.hpp"
#include "twinsight/eval/benchmark_report.hpp"
#include "twinsight/eval/runner.hpp"

namespace twinsight::eval {
namespace {

using fixtures::detection;
using fixtures::robot;
using fixtures::tracklet;

// One frame: robot 1 (teammate) and robot 11 (opponent), both detected and tracked.
Table1 frame_with_opponent(int opponent_label) {
  ScoreOptions opt;
  opt.opponent_ids = {11};
  Scorer sc(opt);
  const cv::Rect2f a(100, 100, 50, 100), b(400, 100, 50, 100);
  pipeline::FrameOutput out;
  out.observations = {detection(a, {125, 200}, 1.0), detection(b, {425, 200}, 1.0)};
  out.tracklets = {tracklet(10, out.observations[0]), tracklet(11, out.observations[1])};
  sc.add_frame(0, {robot(1, a, 2.0), robot(11, b, 3.0)}, out, {{10, 1}, {11, opponent_label}});
  return sc.table();
}

TEST(Scorer, AnOpponentWithATeammatesLabelIsWrong) {
  const Table1 right = frame_with_opponent(-1);
  EXPECT_EQ(right.opponent_frames, 1);
  EXPECT_EQ(right.opponent_labelled_frames, 0);
  EXPECT_EQ(right.id_frames_right, 1);
  const Table1 wrong = frame_with_opponent(1);
  EXPECT_EQ(wrong.opponent_labelled_frames, 1);
  EXPECT_DOUBLE_EQ(wrong.opponent_mislabel_rate(), 1.0);
  EXPECT_EQ(wrong.id_frames, 1);
  EXPECT_EQ(wrong.id_frames_right, 0);
  EXPECT_EQ(wrong.detected, 2);  // opponents are robots to detect
  EXPECT_NE(format_markdown(wrong, {}).find("opponents carrying a teammate's label"),
            std::string::npos);
}

TEST(TeamMismatch, NamesUnidentifiableAndAbsentRobots) {
  EXPECT_EQ(team_mismatch({1, 2, 3}, {1, 2, 3}), "");
  EXPECT_EQ(team_mismatch({1, 2, 3}, {}), "");
  EXPECT_EQ(team_mismatch({1, 2, 3, 4, 5}, {1, 2, 3}),
            "the sequence's team is [1, 2, 3, 4, 5], identifier.robot_ids is [1, 2, 3]: robots "
            "[4, 5] cannot be identified");
  EXPECT_EQ(team_mismatch({1, 2}, {1, 2, 6}),
            "the sequence's team is [1, 2], identifier.robot_ids is [1, 2, 6]: robots [6] are "
            "not in the sequence");
}

TEST(Benchmark, PoolingSumsCountsAndKeepsRobotsApart) {
  Table1 a, b;
  a.frames = 10;
  a.eligible = 10;
  a.detected = 9;
  a.id_switches = {{1, 1}};
  a.id_labelled_frames = {{1, 10}};
  b.frames = 30;
  b.eligible = 30;
  b.detected = 15;
  b.id_switches = {{1, 2}};
  b.id_labelled_frames = {{1, 30}};
  Table1 pooled;
  accumulate(pooled, a);
  accumulate(pooled, b);
  EXPECT_EQ(pooled.frames, 40);
  EXPECT_DOUBLE_EQ(pooled.detection_rate(), 24.0 / 40.0);  // not the mean of 0.9 and 0.5
  EXPECT_EQ(pooled.total_id_switches(), 3);
  EXPECT_EQ(pooled.id_labelled_frames.size(), 2U);  // robot 1 of a and robot 1 of b
  EXPECT_DOUBLE_EQ(switches_per_1000_robot_frames(pooled), 1000.0 * 3 / 40);
}

ScenarioResult result(const std::string& name, double height, int robots, int detected) {
  ScenarioResult r;
  r.entry = {name, SuiteKind::kRandom, 1, "", false};
  r.traits.camera_height_m = height;
  r.traits.light_level = 1.0;
  r.traits.robots = robots;
  r.table.frames = 100;
  r.table.eligible = 100;
  r.table.detected = detected;
  return r;
}

TEST(Benchmark, ReportFindsTheWorstAndBinsTheTraits) {
  std::vector<ScenarioResult> rs = {result("low", 0.7, 2, 90), result("high", 1.5, 6, 60),
                                    result("mid", 1.0, 4, 99)};
  ScenarioResult named = result("crossing", 1.0, 3, 10);
  named.entry.kind = SuiteKind::kNamed;
  rs.push_back(named);
  const BenchmarkReport rep = make_report(rs);
  EXPECT_EQ(rep.random_pooled.scenarios, 3);  // the named one is reported, not pooled
  EXPECT_DOUBLE_EQ(rep.random_pooled.pooled.detection_rate(), 249.0 / 300.0);
  ASSERT_FALSE(rep.worst.empty());
  EXPECT_EQ(rep.worst[0].metric, "detection");
  EXPECT_EQ(rep.worst[0].scenario, "high");
  ASSERT_EQ(rep.by_camera_height.size(), 3U);
  EXPECT_EQ(rep.by_camera_height[0].scenarios, 1);
  EXPECT_EQ(rep.by_camera_height[1].scenarios, 1);
  EXPECT_EQ(rep.by_camera_height[2].scenarios, 1);  // 1.5 m falls in the closed last bin
  const auto j = nlohmann::json::parse(format_report_json(rep));
  EXPECT_EQ(j["randomized_scenarios"], 3);
  EXPECT_EQ(j["scenarios"].size(), 4U);
  EXPECT_EQ(j["worst"]["detection"]["scenario"], "high");
  EXPECT_NE(format_report_markdown(rep).find("crossing (named)"), std::string::npos);
  EXPECT_FALSE(render_report_png(rep).empty());
}

TEST(Benchmark, SuiteUsesTheEvaluationSeedsAndEvalScenarios) {
  const auto suite = benchmark_suite(30, true);
  int random = 0;
  for (const SuiteEntry& e : suite) {
    EXPECT_GE(e.seed, kEvalSeedFirst);
    EXPECT_LE(e.seed, kEvalSeedLast);
    if (e.kind == SuiteKind::kRandom) ++random;
    if (e.kind == SuiteKind::kNamed) {
      EXPECT_EQ(e.name.rfind("train", 0), std::string::npos);
    }
  }
  EXPECT_EQ(random, 30);
  EXPECT_GT(suite.size(), 30U);  // and the named eval scenarios
  EXPECT_LT(kTrainSeedLast, kDevSeedFirst);
  EXPECT_LT(kDevSeedLast, kEvalSeedFirst);
}

// A real render and score of one randomized scenario (a few frames), twice:
// the second run reads the cache and gives the same figures; one and two jobs agree.
TEST(Benchmark, RendersOnceThenScoresFromTheCache) {
  const std::string cache = std::string(TWINSIGHT_BINARY_DIR) + "/benchmark_test_cache";
  std::filesystem::remove_all(cache);
  std::vector<SuiteEntry> suite = benchmark_suite(2, false);
  BenchmarkOptions opt;
  opt.cache_dir = cache;
  opt.max_frames = 4;
  opt.jobs = 2;
  const pipeline::ProcessorConfig cfg;
  const auto first = run_benchmark(suite, cfg, {}, opt);
  opt.jobs = 1;
  const auto second = run_benchmark(suite, cfg, {}, opt);
  ASSERT_EQ(first.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(first[i].rendered);
    EXPECT_FALSE(second[i].rendered);
    EXPECT_EQ(first[i].table.frames, 4);
    EXPECT_EQ(first[i].table.eligible, second[i].table.eligible);
    EXPECT_EQ(first[i].table.detected, second[i].table.detected);
    EXPECT_EQ(first[i].table.foot_ok, second[i].table.foot_ok);
    EXPECT_EQ(first[i].table.heading_ok, second[i].table.heading_ok);
  }
  EXPECT_TRUE(std::filesystem::exists(cache + "/" + suite[0].name + "/scenario.yaml"));
}

}  // namespace
}  // namespace twinsight::eval
