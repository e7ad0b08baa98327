// The cost models on their own (include/twinsight/ident/cost_model.hpp): one pair at a
// time, hand-built tracklets and memories.
#include "twinsight/ident/cost_model.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "ident/scenario.hpp"
#include "twinsight/ident/rules.hpp"

namespace twinsight::ident {
namespace {

using testing::ScriptedLookup;
using testing::ScriptedTracks;
using testing::stamp_of;

constexpr int kFrames = 12;

/// Tracklet 4 seen facing `seen_rad` for kFrames frames at (3, 0.5) m.
track::Tracklet seen_tracklet(double seen_rad, unsigned seed = 3) {
  ScriptedTracks tracks(seed);
  for (int f = 0; f < kFrames; ++f) tracks.see(4, f, {3.0, 0.5}, seen_rad, 0.0);
  return tracks.list().front();
}

ScriptedLookup stream_of(double heading_rad) { return testing::constant_lookup(1, heading_rad); }

/// The cost of `t` with robot 1 at the last frame, gamma 0.5.
PairCost cost_of(const CostModel& model, const track::Tracklet& t, const RobotMemory& mem,
                 const ScriptedLookup& lookup, std::optional<double> newest,
                 const Evidence* evidence = nullptr) {
  const std::optional<cv::Point2d> ground = newest_ground_m(t);
  const PairContext pair{t,      1,      mem,    newest, evidence, ground, newest_position_px(t),
                         lookup, 0.5,    stamp_of(kFrames - 1)};
  std::vector<HeadingPair> scratch;
  return model.cost(pair, scratch);
}

TEST(CostModel, ModeIsChosenOnceFromTheConfig) {
  IdentifierConfig c;
  c.stream_lag_ms = 300.0;
  c.bind_confirm_frames = 3;
  c.encounter_overlap = 0.3;
  c.evidence_time_constant_s = 0.0;
  const auto improved = make_cost_model(c);
  EXPECT_NE(dynamic_cast<const ImprovedCost*>(improved.get()), nullptr);
  EXPECT_EQ(improved->rules().stream_lag_ns, 300'000'000);
  EXPECT_EQ(improved->rules().confirm_frames, 3);
  EXPECT_DOUBLE_EQ(improved->rules().encounter_overlap, 0.3);
  EXPECT_FALSE(improved->rules().evidence);
  c.evidence_time_constant_s = 3.0;
  EXPECT_TRUE(make_cost_model(c)->rules().evidence);
  c.mode = CostMode::kPaper;
  const auto paper = make_cost_model(c);
  EXPECT_NE(dynamic_cast<const PaperCost*>(paper.get()), nullptr);
  EXPECT_EQ(paper->rules().stream_lag_ns, 0) << "paper mode: no rule around G";
  EXPECT_EQ(paper->rules().confirm_frames, 1);
  EXPECT_DOUBLE_EQ(paper->rules().encounter_overlap, 0.0);
}

TEST(CostModel, PaperCostIsThePapersG) {
  IdentifierConfig c;
  c.mode = CostMode::kPaper;
  const PaperCost model(c);
  const track::Tracklet t = seen_tracklet(0.3);
  const ScriptedLookup lookup = stream_of(0.5);
  RobotMemory mem;
  mem.tracklet_id = 4;  // bound: still no bonus in paper mode
  const PairCost fresh = cost_of(model, t, mem, lookup, 0.5);
  // gamma 0.5: 0.5 / pi * 0.2 + 0.5 * (C_max / C_max), never assigned.
  EXPECT_NEAR(fresh.raw, 0.5 / kPi * 0.2 + 0.5, 1e-12);
  EXPECT_EQ(fresh.g, fresh.raw);
  EXPECT_TRUE(fresh.by_heading);
  const PairCost stale = cost_of(model, t, mem, lookup, std::nullopt);
  EXPECT_EQ(stale.raw, kNoEvidenceCost) << "stale robots have no usable column";
  EXPECT_FALSE(stale.by_heading);
}

TEST(CostModel, ImprovedCostHoldsGatesAndLowersTheBoundTracklet) {
  const ImprovedCost model{IdentifierConfig{}};
  const track::Tracklet t = seen_tracklet(0.3);
  RobotMemory mem;
  const PairCost fresh = cost_of(model, t, mem, stream_of(0.5), 0.5);
  EXPECT_TRUE(fresh.by_heading);
  EXPECT_EQ(fresh.g, fresh.raw) << "not bound: no bonus";
  mem.tracklet_id = 4;
  const PairCost bound = cost_of(model, t, mem, stream_of(0.5), 0.5);
  EXPECT_NEAR(bound.g, bound.raw - 0.05, 1e-12) << "bound_bonus";
  const PairCost gated = cost_of(model, t, mem, stream_of(2.0), 2.0);
  EXPECT_EQ(gated.raw, kNoEvidenceCost) << "mean error 1.7 rad > 1.0: evidence disagrees";
  EXPECT_FALSE(gated.by_heading);
  const PairCost held = cost_of(model, t, mem, stream_of(0.5), std::nullopt);
  EXPECT_EQ(held.raw, 1.0) << "stale stream: hold_cost";
  EXPECT_FALSE(held.by_heading);
}

TEST(CostModel, StaleHeadingGateRefusesToHoldADisagreeingTracklet) {
  IdentifierConfig c;
  c.stale_heading_gate_rad = 1.0;
  const ImprovedCost model(c);
  const track::Tracklet t = seen_tracklet(0.3);
  RobotMemory mem;
  mem.tracklet_id = 4;
  mem.has_broadcast = true;
  mem.broadcast_heading_rad = 0.4;
  EXPECT_EQ(cost_of(model, t, mem, stream_of(0.0), std::nullopt).raw, 1.0);
  mem.broadcast_heading_rad = 2.5;
  EXPECT_EQ(cost_of(model, t, mem, stream_of(0.0), std::nullopt).raw, kNoEvidenceCost);
}

TEST(CostModel, ImprovedCostRefusesOpponentsAndUnreachablePairs) {
  IdentifierConfig c;
  c.max_robot_speed_mps = 0.6;
  const ImprovedCost model(c);
  track::Tracklet t = seen_tracklet(0.5);
  RobotMemory mem;
  EXPECT_EQ(cost_of(model, t, mem, stream_of(0.5), 0.5).refusal, PairRefusal::kNone);
  mem.seen = true;
  mem.last_seen_ns = stamp_of(kFrames - 2);
  mem.has_ground = true;
  mem.ground_xy_m = {3.0, -3.0};  // 3.5 m away 50 ms ago
  mem.filter_stamp_ns = mem.last_seen_ns;
  const PairCost far = cost_of(model, t, mem, stream_of(0.5), 0.5);
  EXPECT_EQ(far.refusal, PairRefusal::kUnreachable);
  EXPECT_EQ(far.raw, kNoEvidenceCost);
  mem = RobotMemory{};
  t.team = TeamVerdict::kOpponent;
  const PairCost opponent = cost_of(model, t, mem, stream_of(0.5), 0.5);
  EXPECT_EQ(opponent.refusal, PairRefusal::kOpponent);
  EXPECT_EQ(opponent.raw, kNoEvidenceCost);
}

TEST(CostModel, LongTermEvidenceReplacesTheBufferMeanUnlessContradicted) {
  IdentifierConfig c;
  c.evidence_time_constant_s = 3.0;
  c.min_heading_weight = 1.0;  // heading term only: G = mean / pi
  const ImprovedCost model(c);
  const track::Tracklet t = seen_tracklet(0.3);
  RobotMemory mem;
  const Evidence agree{0, 0, /*sum_w=*/10.0, /*sum_wd=*/3.0, /*count=*/10.0};  // mean 0.3 rad
  const PairCost used = cost_of(model, t, mem, stream_of(0.4), 0.4, &agree);
  EXPECT_NEAR(used.raw, 0.3 / kPi, 1e-12);
  EXPECT_FALSE(used.evidence_void);
  Evidence disagree = agree;  // long-term mean 1.5 rad: disagrees, the buffer agrees
  disagree.sum_wd = 15.0;
  const PairCost voided = cost_of(model, t, mem, stream_of(0.4), 0.4, &disagree);
  EXPECT_TRUE(voided.evidence_void) << "a tracker swap: the buffer decides";
  EXPECT_TRUE(voided.by_heading);
}

}  // namespace
}  // namespace twinsight::ident
