// The team stage in the chain (team.enabled): on a randomized training scene with
// two opponents (their colour marker on the upper arms), the tracklets matched to
// opponents are judged kOpponent, those matched to teammates kOwn, and no opponent
// ever carries a teammate's label. Real sim frames, real models.
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/sim/random_scenario.hpp"
#include "twinsight/sim/sequence_writer.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::eval {
namespace {
namespace fs = std::filesystem;

constexpr int kFrames = 90;
constexpr std::uint64_t kSeed = 100009;  // training range: 5 robots, 2 of them opponents

/// Intersection over union of two boxes.
double iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float i = (a & b).area();
  return i <= 0.F ? 0.0 : i / (a.area() + b.area() - i);
}

struct Verdicts {
  int opponent_as_opponent = 0, opponent_as_own = 0;
  int own_as_own = 0, own_as_opponent = 0;
  int opponent_labelled = 0;
};

TEST(TeamMarkerWiring, OpponentsAreJudgedByTheirMarkerAndNeverLabelled) {
  const std::string dir =
      std::string(TWINSIGHT_BINARY_DIR) + "/team_marker_seq_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const sim::ScenarioSource src =
      sim::draw_random_scenario(sim::RandomRanges{}, kSeed, sim::ScenarioUse::kTrain);
  {
    sim::World world(src.scenario, kSeed);
    sim::SequenceWriter writer(dir, world, kSeed);
    for (int i = 0; i < kFrames; ++i) writer.write(world.step());
  }
  const dataset::Sequence seq = dataset::load_sequence(dir);
  ASSERT_EQ(seq.opponent_ids.size(), 2U);
  pipeline::ProcessorConfig cfg;
  cfg.team.enabled = true;
  Verdicts v;
  RunOptions opt;
  opt.on_frame = [&](int i, const pipeline::FrameOutput& out, const pipeline::FrameProcessor& p) {
    for (const track::Tracklet& t : out.tracklets) {
      if (t.history.empty() || !t.history.front().detected) continue;
      for (const dataset::RobotTruth& r : seq.truth[static_cast<std::size_t>(i)]) {
        if (r.visible_fraction < 0.9 || iou(r.box, t.history.front().obs.box) < 0.5) continue;
        const bool opp = seq.is_opponent(r.robot_id);
        const bool says_opp = t.team == TeamVerdict::kOpponent;
        const bool says_own = t.team == TeamVerdict::kOwn;
        v.opponent_as_opponent += opp && says_opp;
        v.opponent_as_own += opp && says_own;
        v.own_as_own += !opp && says_own;
        v.own_as_opponent += !opp && says_opp;
        v.opponent_labelled += opp && p.identifier().robot_for_tracklet(t.id) >= 0;
      }
    }
  };
  run_sequence(seq, cfg, {}, {}, opt);
  fs::remove_all(dir);
  EXPECT_GT(v.opponent_as_opponent, 60);
  EXPECT_GT(v.own_as_own, 100);
  EXPECT_LE(v.opponent_as_own, v.opponent_as_opponent / 20);
  EXPECT_LE(v.own_as_opponent, v.own_as_own / 20);
  EXPECT_EQ(v.opponent_labelled, 0);
}

}  // namespace
}  // namespace twinsight::eval
