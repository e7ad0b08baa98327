// Each rule of docs/identification.md on its own (include/twinsight/ident/rules.hpp),
// on hand-built slots, memories and matrices.
#include "twinsight/ident/rules.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ident/scenario.hpp"
#include "twinsight/core/angle.hpp"

namespace twinsight::ident {
namespace {

using testing::constant_lookup;
using testing::ScriptedLookup;
using testing::stamp_of;

/// A detected slot at `frame` with seen heading `heading_rad` (none when nullopt).
track::TrackletSample slot(int frame, std::optional<double> heading_rad, double confidence = 1.0) {
  track::TrackletSample s;
  s.stamp_ns = stamp_of(frame);
  s.detected = true;
  s.obs.ground_status = GroundStatus::kValid;
  if (heading_rad) {
    s.obs.has_heading = true;
    s.obs.abs_heading_rad = *heading_rad;
    s.obs.heading_confidence = confidence;
  }
  return s;
}

/// A tracklet whose history holds `slots` (given oldest first; stored newest first).
track::Tracklet tracklet_of_slots(int id, const std::vector<track::TrackletSample>& slots) {
  track::Tracklet t;
  t.id = id;
  t.state = track::TrackletState::kConfirmed;
  for (const auto& s : slots) t.history.push_front(s);
  return t;
}

// ---- slots and heading pairs -------------------------------------------------------

TEST(Rules, SeenHeadingNeedsADetectionAHeadingAndABearing) {
  track::TrackletSample s = slot(0, 0.5);
  EXPECT_TRUE(has_seen_heading(s));
  s.obs.ground_status = GroundStatus::kAboveHorizon;
  EXPECT_FALSE(has_seen_heading(s)) << "no bearing above the horizon";
  s = slot(0, std::nullopt);
  EXPECT_FALSE(has_seen_heading(s));
  s = slot(0, 0.5);
  s.detected = false;
  EXPECT_FALSE(has_seen_heading(s));
  EXPECT_FALSE(has_ground(s));
}

TEST(Rules, StreamPairsTakeTheNewestSlotsWithBothHeadings) {
  // Frames 0..5; frame 3 has no seen heading; the stream is out at frame 1.
  std::vector<track::TrackletSample> slots;
  for (int f = 0; f < 6; ++f) slots.push_back(slot(f, f == 3 ? std::nullopt : std::optional(0.1 * f)));
  const track::Tracklet t = tracklet_of_slots(4, slots);
  ScriptedLookup lookup = constant_lookup(1, 0.7);
  lookup.outages[1] = {1, 2};
  std::vector<HeadingPair> pairs;
  stream_pairs(t, 10, kAllSlots, lookup, 1, pairs);
  ASSERT_EQ(pairs.size(), 4U);  // frames 5, 4, 2, 0
  EXPECT_DOUBLE_EQ(pairs[0].seen_rad, 0.5);
  EXPECT_DOUBLE_EQ(pairs[2].seen_rad, 0.2);
  EXPECT_DOUBLE_EQ(pairs[3].broadcast_rad, 0.7);
  stream_pairs(t, 3, kAllSlots, lookup, 1, pairs);
  EXPECT_EQ(pairs.size(), 2U) << "the newest 3 slots: frames 5, 4 (3 has no heading)";
  stream_pairs(t, 10, stamp_of(2), lookup, 1, pairs);
  EXPECT_EQ(pairs.size(), 2U) << "only slots after frame 2";
}

TEST(Rules, LastBroadcastPairsUseTheRememberedHeadingOnly) {
  const track::Tracklet t = tracklet_of_slots(4, {slot(0, 0.1), slot(1, 0.2)});
  RobotMemory mem;
  std::vector<HeadingPair> pairs;
  last_broadcast_pairs(t, 10, kAllSlots, mem, pairs);
  EXPECT_TRUE(pairs.empty()) << "never broadcast: no pairs";
  mem.has_broadcast = true;
  mem.broadcast_heading_rad = -1.0;
  last_broadcast_pairs(t, 10, kAllSlots, mem, pairs);
  ASSERT_EQ(pairs.size(), 2U);
  EXPECT_DOUBLE_EQ(pairs[0].broadcast_rad, -1.0);
  EXPECT_DOUBLE_EQ(pairs[1].broadcast_rad, -1.0);
}

// ---- stream lag --------------------------------------------------------------------

/// A stream that is fresh but covers only stamps up to `covered_until`.
class LateLookup final : public HeadingLookup {
 public:
  explicit LateLookup(TimeNs covered_until) : covered_until_(covered_until) {}
  std::vector<int> robots() const override { return {1}; }
  std::optional<double> heading_at(int, TimeNs t) const override {
    if (t > covered_until_) return std::nullopt;
    return 0.25;
  }
  bool is_stale(int, TimeNs) const override { return false; }

 private:
  TimeNs covered_until_;
};

TEST(Rules, StreamLagStandsInForALateButFreshStream) {
  const TimeNs stamp = stamp_of(10);
  const LateLookup late(stamp - 2 * kLagStepNs);  // covered up to 40 ms before the frame
  EXPECT_FALSE(fresh_heading(late, 1, stamp, 0)) << "lag 0: the paper's rule";
  EXPECT_FALSE(fresh_heading(late, 1, stamp, kLagStepNs + kLagStepNs / 2));
  ASSERT_TRUE(fresh_heading(late, 1, stamp, 2 * kLagStepNs));
  EXPECT_DOUBLE_EQ(*fresh_heading(late, 1, stamp, 2 * kLagStepNs), 0.25);
  ScriptedLookup stale = constant_lookup(1, 0.25);
  stale.outages[1] = {0, 100};
  EXPECT_FALSE(fresh_heading(stale, 1, stamp, 10 * kLagStepNs)) << "a stale stream is not fresh";
}

// ---- heading verdicts (heading gate, stale heading gate, encounter confirmation) ------

TEST(Rules, HeadingVerdictNeedsTauPairsAndComparesTheMean) {
  const std::vector<HeadingPair> pairs = {{0.0, 0.2, 1.0}, {0.0, 0.6, 0.0}, {0.0, 0.4, 1.0}};
  EXPECT_EQ(judge_heading_pairs(pairs, 4, false, 1.0), HeadingVerdict::kNone);
  EXPECT_EQ(judge_heading_pairs(pairs, 3, false, 0.41), HeadingVerdict::kAgrees) << "mean 0.4";
  EXPECT_EQ(judge_heading_pairs(pairs, 3, false, 0.39), HeadingVerdict::kDisagrees);
  EXPECT_EQ(judge_heading_pairs(pairs, 3, false, 0.35), HeadingVerdict::kDisagrees);
  EXPECT_EQ(judge_heading_pairs(pairs, 3, true, 0.35), HeadingVerdict::kAgrees)
      << "weighted mean 0.3 (the 0.6 pair has weight 0)";
}

// ---- long-term evidence --------------------------------------------------------------

TEST(Rules, EvidenceCountsEachFinalSlotOnceWithDecayAndCap) {
  // Slots at frames 0..3 (50 ms apart) seen at 0, broadcast 0.5; frame 2 seen at pi (capped).
  std::vector<track::TrackletSample> slots;
  for (int f = 0; f < 4; ++f) slots.push_back(slot(f, f == 2 ? kPi : 0.0, 0.01));
  const track::Tracklet t = tracklet_of_slots(4, slots);
  const ScriptedLookup lookup = constant_lookup(1, 0.5);
  const EvidenceParams p{1.0, 1.6, true};
  Evidence e;
  accumulate_evidence(e, t, lookup, 1, stamp_of(2), p);  // frame 3 is not final yet
  EXPECT_EQ(e.consumed_ns, stamp_of(2));
  const double k = std::exp(-0.05);  // decay over one 50 ms slot, time constant 1 s
  const double w = 0.05;             // confidence 0.01 raised to the 0.05 floor
  EXPECT_NEAR(e.count, (1.0 * k + 1.0) * k + 1.0, 1e-12);
  EXPECT_NEAR(e.sum_w, ((w * k) + w) * k + w, 1e-12);
  EXPECT_NEAR(e.sum_wd, ((w * 0.5) * k + w * 0.5) * k + w * 1.6, 1e-12);
  const Evidence once = e;
  accumulate_evidence(e, t, lookup, 1, stamp_of(2), p);
  EXPECT_DOUBLE_EQ(e.count, once.count) << "no slot counted twice";
  accumulate_evidence(e, t, lookup, 1, stamp_of(3), p);
  EXPECT_NEAR(e.count, once.count * k + 1.0, 1e-12);
}

TEST(Rules, LongTermMeanOnceTauPairsAndVoidKeepsTheConsumedSlots) {
  Evidence e{/*consumed_ns=*/77, /*last_ns=*/70, /*sum_w=*/2.0, /*sum_wd=*/1.0, /*count=*/4.9};
  EXPECT_FALSE(long_term_mean(e, 5));
  e.count = 5.0;
  ASSERT_TRUE(long_term_mean(e, 5));
  EXPECT_DOUBLE_EQ(*long_term_mean(e, 5), 0.5);
  void_evidence(e);
  EXPECT_EQ(e.consumed_ns, 77);
  EXPECT_EQ(e.last_ns, 0);
  EXPECT_EQ(e.count, 0.0);
  EXPECT_FALSE(long_term_mean(e, 1));
}

TEST(Rules, EvidenceIsContradictedOnlyByABufferVerdictThatDiffers) {
  EXPECT_TRUE(evidence_contradicted(true, true, false));
  EXPECT_TRUE(evidence_contradicted(true, false, true));
  EXPECT_FALSE(evidence_contradicted(true, true, true));
  EXPECT_FALSE(evidence_contradicted(false, false, true)) << "no buffer verdict: no contradiction";
}

// ---- robot memory ----------------------------------------------------------------------

TEST(Rules, GroundFilterResetsOnFirstAndFarMeasurements) {
  IdentifierConfig c;  // position 0.2 s, velocity 0.5 s, reset 1.5 m
  RobotMemory m;
  filter_ground(m, {3.0, 1.0}, stamp_of(0), c);
  EXPECT_TRUE(m.has_ground);
  EXPECT_EQ(m.ground_xy_m, cv::Point2d(3.0, 1.0));
  filter_ground(m, {3.1, 1.0}, stamp_of(4), c);  // 200 ms: one time constant
  EXPECT_NEAR(m.ground_xy_m.x, 3.0 + 0.1 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_GT(m.velocity_m_s.x, 0.0);
  filter_ground(m, {6.0, 1.0}, stamp_of(5), c);
  EXPECT_EQ(m.ground_xy_m, cv::Point2d(6.0, 1.0)) << "farther than 1.5 m: reset";
  EXPECT_EQ(m.velocity_m_s, cv::Point2d(0.0, 0.0));
  EXPECT_DOUBLE_EQ(low_pass_gain(1.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(low_pass_gain(0.0, 1.0), 0.0);
}

TEST(Rules, PredictionUsesVelocityForAtMostMaxPrediction) {
  RobotMemory m;
  m.ground_xy_m = {1.0, 2.0};
  m.velocity_m_s = {0.5, -1.0};
  m.filter_stamp_ns = stamp_of(0);
  EXPECT_EQ(predict_ground(m, stamp_of(10), 1.0), cv::Point2d(1.25, 1.5));  // 0.5 s
  EXPECT_EQ(predict_ground(m, stamp_of(100), 1.0), cv::Point2d(1.5, 1.0));  // capped at 1 s
  EXPECT_EQ(position_distance_px(m, {3.F, 4.F}, 99.0), 99.0) << "never assigned: C_max";
  m.has_pixel = true;
  EXPECT_DOUBLE_EQ(position_distance_px(m, {3.F, 4.F}, 99.0), 5.0);
}

// ---- position continuity -----------------------------------------------------------------

TEST(Rules, ContinuityHoldsTheBoundTrackletAndRebindsNearThePrediction) {
  IdentifierConfig c;  // hold 1.0, rebind 1.0 m, memory 10 s
  RobotMemory m;
  m.seen = true;
  m.last_seen_ns = stamp_of(0);
  m.has_ground = true;
  m.ground_xy_m = {3.0, 0.0};
  m.filter_stamp_ns = stamp_of(0);
  const std::optional<cv::Point2d> near = cv::Point2d(3.0, 0.5);
  const std::optional<cv::Point2d> far = cv::Point2d(3.0, 1.5);
  EXPECT_EQ(continuity_cost(m, true, far, stamp_of(1), c), 1.0) << "hold";
  EXPECT_DOUBLE_EQ(*continuity_cost(m, false, near, stamp_of(1), c), 1.25);
  EXPECT_FALSE(continuity_cost(m, false, far, stamp_of(1), c));
  EXPECT_FALSE(continuity_cost(m, false, std::nullopt, stamp_of(1), c));
  EXPECT_FALSE(continuity_cost(m, false, near, stamp_of(0) + from_seconds(10.5), c))
      << "forgotten";
  c.rebind_max_distance_m = 0.0;
  EXPECT_FALSE(continuity_cost(m, false, near, stamp_of(1), c)) << "0 disables";
}

// ---- gates -------------------------------------------------------------------------------

TEST(Rules, ReachabilityGateFromMemory) {
  IdentifierConfig c;
  c.max_robot_speed_mps = 0.0;
  RobotMemory m;
  m.seen = true;
  m.last_seen_ns = stamp_of(0);
  m.has_ground = true;
  m.ground_xy_m = {3.0, 0.0};
  const std::optional<cv::Point2d> far = cv::Point2d(3.0, 3.0);
  EXPECT_TRUE(reachable_from_memory(m, far, stamp_of(20), c)) << "speed 0: gate off";
  c.max_robot_speed_mps = 0.6;  // 1 s: 0.6 + 0.5 + 0.15 x 4.24 = 1.74 m < 3 m
  EXPECT_FALSE(reachable_from_memory(m, far, stamp_of(20), c));
  EXPECT_TRUE(reachable_from_memory(m, std::nullopt, stamp_of(20), c)) << "no ground point";
  EXPECT_TRUE(reachable_from_memory(m, far, stamp_of(0) + from_seconds(11.0), c))
      << "forgotten: anywhere";
  m.has_ground = false;
  EXPECT_TRUE(reachable_from_memory(m, far, stamp_of(20), c)) << "no remembered position";
}

TEST(Rules, OpponentRefusalAndBoundBonus) {
  track::Tracklet t;
  EXPECT_FALSE(refused_as_opponent(t));
  t.team = TeamVerdict::kOwn;
  EXPECT_FALSE(refused_as_opponent(t));
  t.team = TeamVerdict::kOpponent;
  EXPECT_TRUE(refused_as_opponent(t));
  EXPECT_DOUBLE_EQ(with_bound_bonus(0.3, 0.05), 0.25);
  EXPECT_DOUBLE_EQ(with_bound_bonus(0.03, 0.05), 0.0) << "never below 0";
}

// ---- encounters --------------------------------------------------------------------------

TEST(Rules, BoxesMeetBeyondTheOverlapShareOfTheSmallerBox) {
  const cv::Rect2f a(0.F, 0.F, 10.F, 10.F);
  EXPECT_TRUE(boxes_meet(a, cv::Rect2f(6.F, 0.F, 10.F, 10.F), 0.3)) << "40 % of the smaller";
  EXPECT_FALSE(boxes_meet(a, cv::Rect2f(8.F, 0.F, 10.F, 10.F), 0.3)) << "20 %";
  EXPECT_TRUE(boxes_meet(a, cv::Rect2f(2.F, 2.F, 2.F, 2.F), 0.9)) << "inside: 100 %";
  EXPECT_FALSE(boxes_meet(a, cv::Rect2f(2.F, 2.F, 0.F, 0.F), 0.0)) << "empty box";
}

TEST(Rules, EncounterConfirmedByTauPairsSeenAfterIt) {
  IdentifierConfig c;  // tau 5, gate 1.0 rad
  std::vector<track::TrackletSample> slots;
  for (int f = 0; f < 12; ++f) slots.push_back(slot(f, 0.3));
  const track::Tracklet t = tracklet_of_slots(4, slots);
  const ScriptedLookup agrees = constant_lookup(1, 0.4);
  const ScriptedLookup disagrees = constant_lookup(1, 2.0);
  RobotMemory m;
  EXPECT_TRUE(encounter_confirmed(t, stamp_of(6), 1, true, m, agrees, c)) << "5 pairs after";
  EXPECT_FALSE(encounter_confirmed(t, stamp_of(7), 1, true, m, agrees, c)) << "only 4";
  EXPECT_FALSE(encounter_confirmed(t, stamp_of(2), 1, true, m, disagrees, c));
  EXPECT_FALSE(encounter_confirmed(t, stamp_of(2), 1, false, m, agrees, c))
      << "stale and never broadcast: nothing to compare";
  m.has_broadcast = true;
  m.broadcast_heading_rad = 0.5;
  c.stale_heading_gate_rad = 0.5;
  EXPECT_TRUE(encounter_confirmed(t, stamp_of(2), 1, false, m, disagrees, c))
      << "stale: against the last broadcast heading";
}

// ---- assignment and the ambiguity margin ------------------------------------------------------

/// Tracklets 10 and 11 (rows 0 and 1).
std::vector<track::Tracklet> tracklets_10_11() {
  std::vector<track::Tracklet> ts(2);
  ts[0].id = 10;
  ts[1].id = 11;
  return ts;
}

std::vector<const track::Tracklet*> pointers(const std::vector<track::Tracklet>& v) {
  std::vector<const track::Tracklet*> p;
  for (const auto& t : v) p.push_back(&t);
  return p;
}

TEST(Rules, AssignmentGivesNoLabelAtNoEvidenceCost) {
  Eigen::MatrixXd g(2, 2);
  g << 0.2, 0.3,  //
      0.4, kNoEvidenceCost;
  EXPECT_EQ(assign_rows(g), (std::vector<int>{1, 0}));
  g(0, 1) = kNoEvidenceCost;
  g(1, 0) = kNoEvidenceCost;
  EXPECT_EQ(assign_rows(g), (std::vector<int>{0, -1})) << "the pair at 2.0 is no label";
  EXPECT_EQ(assign_rows(Eigen::MatrixXd(0, 3)), (std::vector<int>{-1, -1, -1}));
}

TEST(Rules, KeepCurrentIfFreeOnlyWhenNotTakenAndAllowed) {
  const std::vector<track::Tracklet> ts = tracklets_10_11();
  const auto rows = pointers(ts);
  Eigen::MatrixXd g(2, 1);
  g << 0.5, kNoEvidenceCost;
  std::vector<std::uint8_t> taken = {0, 0};
  EXPECT_EQ(keep_current_if_free(rows, 11, 0, g, taken), -1) << "G 2.0: not this robot's";
  EXPECT_EQ(keep_current_if_free(rows, 10, 0, g, taken), 0);
  EXPECT_EQ(taken[0], 1);
  EXPECT_EQ(keep_current_if_free(rows, 10, 0, g, taken), -1) << "taken now";
  EXPECT_EQ(keep_current_if_free(rows, 12, 0, g, taken), -1) << "not in view";
}

TEST(Rules, AmbiguousNewHeadingBindingKeepsTheCurrentTrackletWhenFree) {
  // Two tracklets, two robots; robot 0 holds tracklet 10 and the assignment moves it to 11,
  // which robot 1 fits almost as well.
  const std::vector<track::Tracklet> ts = tracklets_10_11();
  const auto rows = pointers(ts);
  Eigen::MatrixXd raw(2, 2);
  raw << 0.5, kNoEvidenceCost,  //
      0.20, 0.22;
  const std::vector<std::uint8_t> by_heading = {1, 0, 1, 1};
  std::vector<int> assignment = {1, -1};
  EXPECT_EQ(refuse_ambiguous(rows, {10, -1}, raw, by_heading, 0.0, assignment), 0) << "off";
  EXPECT_EQ(assignment, (std::vector<int>{1, -1}));
  EXPECT_EQ(refuse_ambiguous(rows, {10, -1}, raw, by_heading, 0.05, assignment), 1);
  EXPECT_EQ(assignment, (std::vector<int>{0, -1})) << "back to its free current tracklet";
  assignment = {1, 0};  // robot 1 took tracklet 10: robot 0 gets none
  raw(0, 1) = 0.6;
  EXPECT_EQ(refuse_ambiguous(rows, {10, -1}, raw, by_heading, 0.05, assignment), 1);
  EXPECT_EQ(assignment, (std::vector<int>{-1, 0}));
  assignment = {0, 1};  // no new heading binding of robot 0; robot 1's is by position
  const std::vector<std::uint8_t> by_position = {1, 0, 0, 0};
  EXPECT_EQ(refuse_ambiguous(rows, {10, -1}, raw, by_position, 0.05, assignment), 0);
}

// ---- confidences -------------------------------------------------------------------------------

TEST(Rules, ConfidenceOfHeadingAndPositionBindingsAndItsDecay) {
  EXPECT_DOUBLE_EQ(binding_confidence(0.25, true), 0.75);
  EXPECT_DOUBLE_EQ(binding_confidence(1.25, false), 0.375);
  EXPECT_DOUBLE_EQ(binding_confidence(0.5, false), 0.5) << "clamped: 0.5 (2 - G) <= 0.5";
  EXPECT_DOUBLE_EQ(predicted_confidence(0.8, 2.5, 10.0), 0.6);
  EXPECT_DOUBLE_EQ(predicted_confidence(0.8, 12.0, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(predicted_confidence(0.8, 1.0, 0.0), 0.0) << "no memory";
}

TEST(Rules, UsableRowsAreConfirmedAndLostTrackletsInOrder) {
  std::vector<track::Tracklet> ts(4);
  ts[0].state = track::TrackletState::kLost;
  ts[1].state = track::TrackletState::kTentative;
  ts[2].state = track::TrackletState::kConfirmed;
  ts[3].state = track::TrackletState::kDeleted;
  EXPECT_EQ(usable_rows(ts, false), (std::vector<const track::Tracklet*>{&ts[0], &ts[2]}));
  EXPECT_EQ(usable_rows(ts, true),
            (std::vector<const track::Tracklet*>{&ts[0], &ts[1], &ts[2]}));
}

}  // namespace
}  // namespace twinsight::ident
