// Scripted scenarios for ident::Identifier (hand-built tracklets, no renderer).
#include "twinsight/ident/identifier.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ident/scenario.hpp"
#include "twinsight/core/angle.hpp"
#include "twinsight/ident/rules.hpp"

namespace twinsight::ident {
namespace {

using testing::constant_lookup;
using testing::find_robot;
using testing::labels_unique;
using testing::ScriptedLookup;
using testing::ScriptedTracks;
using testing::stamp_of;
using testing::tracklet_of;

/// The identifier these scenarios measure: no configured team (the lookup's robots), and the
/// rules tuned for the network bar (long-term evidence, bind confirmation, stream lag,
/// encounters, reachability, the stale-stream and mean-error gates) off or wide, each test
/// switching on what it checks.
IdentifierConfig base_config() {
  IdentifierConfig c;
  c.robot_ids.clear();
  c.max_mean_heading_error_rad = 1.0;
  c.evidence_time_constant_s = 0.0;
  c.bind_confirm_frames = 1;
  c.stale_heading_gate_rad = kPi;
  c.encounter_overlap = 0.0;
  c.stream_lag_ms = 0.0;
  c.max_robot_speed_mps = 0.0;
  return c;
}

IdentifierConfig config_for(CostMode mode) {
  IdentifierConfig c = base_config();
  c.mode = mode;
  return c;
}

std::string mode_name(CostMode m) { return m == CostMode::kPaper ? "paper" : "improved"; }

ScriptedLookup two_robot_lookup(double heading_1, double heading_2) {
  ScriptedLookup l;
  l.listed = {1, 2};
  l.streams[1] = [heading_1](int) { return heading_1; };
  l.streams[2] = [heading_2](int) { return heading_2; };
  return l;
}

class BothModes : public ::testing::TestWithParam<CostMode> {};
INSTANTIATE_TEST_SUITE_P(Ident, BothModes, ::testing::Values(CostMode::kPaper, CostMode::kImproved),
                         [](const auto& info) { return mode_name(info.param); });

TEST(Identifier, RobotsWithoutTrackletsAreLost) {
  Identifier ident(base_config());
  const ScriptedLookup lookup = two_robot_lookup(0.0, 1.0);
  const auto& est = ident.update({}, lookup, stamp_of(0));
  ASSERT_EQ(est.size(), 2U);
  for (const auto& e : est) {
    EXPECT_EQ(e.state, IdState::kLost);
    EXPECT_EQ(e.tracklet_id, -1);
    EXPECT_EQ(e.last_seen_ns, 0);
  }
  EXPECT_EQ(est[0].robot_id, 1);
  EXPECT_EQ(est[1].robot_id, 2);
}

// ---- crossing -----------------------------------------------------------------

struct Crossing {
  std::vector<std::vector<RobotEstimate>> frames;
  IdentifierStats stats;
};

// Robot 1 walks from y = +1.5 m to -1.5 m, robot 2 the other way; they cross at
// frame 30 (same ground point). Both detections are missed in frames 28-29 (the
// boxes merge). With `tracker_swaps`, the tracker swaps the tracklets at the
// crossing: from frame 30 tracklet 0 follows robot 2 and tracklet 1 robot 1.
Crossing run_crossing(const IdentifierConfig& cfg, const ScriptedLookup& lookup, bool tracker_swaps,
                      unsigned seed = 11, double noise_rad = 0.15) {
  Identifier ident(cfg);
  ScriptedTracks tracks(seed);
  constexpr int frames = 80;
  Crossing out;
  for (int f = 0; f < frames; ++f) {
    const cv::Point2d p1(3.0, 1.5 - 3.0 * f / 60.0);
    const cv::Point2d p2(3.0, -1.5 + 3.0 * f / 60.0);
    const double h1 = lookup.streams.at(1)(f);
    const double h2 = lookup.streams.at(2)(f);
    if (f == 28 || f == 29) {
      tracks.miss(0, f);
      tracks.miss(1, f);
    } else if (tracker_swaps && f >= 30) {
      tracks.see(0, f, p2, h2, noise_rad);
      tracks.see(1, f, p1, h1, noise_rad);
    } else {
      tracks.see(0, f, p1, h1, noise_rad);
      tracks.see(1, f, p2, h2, noise_rad);
    }
    out.frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
  }
  out.stats = ident.stats();
  return out;
}

TEST_P(BothModes, CrossingTrackletsWithDistinctHeadingsKeepLabels) {
  const ScriptedLookup lookup = two_robot_lookup(0.2, 1.9);
  const Crossing run = run_crossing(config_for(GetParam()), lookup, false);
  for (int f = 10; f < static_cast<int>(run.frames.size()); ++f) {
    const auto& est = run.frames[f];
    EXPECT_EQ(tracklet_of(est, 1), 0) << "frame " << f;
    EXPECT_EQ(tracklet_of(est, 2), 1) << "frame " << f;
    EXPECT_TRUE(labels_unique(est));
  }
  EXPECT_EQ(run.stats.label_changes, 2U) << "no flip at the crossing";
  // During the missed frames the robots are predicted, not identified.
  EXPECT_EQ(find_robot(run.frames[28], 1)->state, IdState::kPredicted);
  EXPECT_EQ(find_robot(run.frames[40], 1)->state, IdState::kIdentified);
}

TEST_P(BothModes, LabelsFollowRobotsWhenTheTrackerSwapsAtTheCrossing) {
  const ScriptedLookup lookup = two_robot_lookup(0.2, 1.9);
  const IdentifierConfig cfg = config_for(GetParam());
  const Crossing run = run_crossing(cfg, lookup, true);
  for (int f = 10; f < 30; ++f) {
    EXPECT_EQ(tracklet_of(run.frames[f], 1), 0) << "frame " << f;
    EXPECT_EQ(tracklet_of(run.frames[f], 2), 1) << "frame " << f;
  }
  // Within one buffer length after the swap the heading evidence moves the labels.
  for (int f = 30 + cfg.buffer_length_frames; f < static_cast<int>(run.frames.size()); ++f) {
    EXPECT_EQ(tracklet_of(run.frames[f], 1), 1) << "frame " << f;
    EXPECT_EQ(tracklet_of(run.frames[f], 2), 0) << "frame " << f;
  }
  for (const auto& est : run.frames) EXPECT_TRUE(labels_unique(est));
  EXPECT_EQ(run.stats.label_changes, 4U) << "one binding each, one swap each, no flip-flop";
}

// Robots crossing with nearly the same heading (0.2 rad apart, seen with 0.3 rad
// noise): at the crossing point positions tie and heading barely separates them,
// so the paper's per-frame G can flip the labels, and R_pos then keeps the flip.
// The bound-tracklet bonus (hysteresis) trusts the tracker instead.
TEST(Identifier, HysteresisReducesCrossingFlipsWhenHeadingsAreAlike) {
  int wrong[2] = {0, 0};  // runs with any wrong label, paper / improved
  for (unsigned seed = 0; seed < 50; ++seed) {
    for (int m = 0; m < 2; ++m) {
      const ScriptedLookup lookup = two_robot_lookup(0.2, 0.4);
      const Crossing run = run_crossing(config_for(m ? CostMode::kImproved : CostMode::kPaper),
                                        lookup, false, seed, 0.3);
      bool bad = false;
      for (int f = 10; f < 80; ++f) bad |= tracklet_of(run.frames[f], 1) != 0;
      wrong[m] += bad ? 1 : 0;
    }
  }
  std::printf(
      "crossing, headings 0.2 rad apart, 50 seeds: runs with a label flip: "
      "paper %d, improved %d\n",
      wrong[0], wrong[1]);
  EXPECT_LT(wrong[1], wrong[0]);
  EXPECT_LE(wrong[1], 10);
}

// ---- broadcast outage ---------------------------------------------------------

struct Outage {
  std::vector<std::vector<RobotEstimate>> frames;
  IdentifierStats stats;
};

// Two robots 2 m apart walk forward; both streams are down for 3 s (frames
// 40-99). At frame 60 (mid-outage) the tracker replaces robot 1's tracklet 0 by
// a new tracklet 7 at the same place.
Outage run_outage(const IdentifierConfig& cfg) {
  ScriptedLookup lookup;
  lookup.listed = {1, 2};
  lookup.streams[1] = [](int f) { return 0.01 * f; };
  lookup.streams[2] = [](int) { return 2.5; };
  lookup.outages[1] = {40, 100};
  lookup.outages[2] = {40, 100};
  Identifier ident(cfg);
  ScriptedTracks tracks(23);
  Outage out;
  for (int f = 0; f < 160; ++f) {
    const cv::Point2d p1(3.0 + 0.01 * f, 1.0);
    const cv::Point2d p2(3.0 + 0.01 * f, -1.0);
    if (f == 60) tracks.remove(0);
    tracks.see(f < 60 ? 0 : 7, f, p1, lookup.streams[1](f));
    tracks.see(1, f, p2, lookup.streams[2](f));
    out.frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
  }
  out.stats = ident.stats();
  return out;
}

TEST(Identifier, IdentitiesHeldThroughThreeSecondBroadcastOutage) {
  const Outage run = run_outage(base_config());
  for (int f = 10; f < 160; ++f) {
    const auto& est = run.frames[f];
    EXPECT_EQ(tracklet_of(est, 1), f < 60 ? 0 : 7) << "frame " << f;
    EXPECT_EQ(tracklet_of(est, 2), 1) << "frame " << f;
    const IdState want = (f >= 40 && f < 100) ? IdState::kPositionOnly : IdState::kIdentified;
    EXPECT_EQ(find_robot(est, 1)->state, want) << "frame " << f;
    EXPECT_EQ(find_robot(est, 2)->state, want) << "frame " << f;
    EXPECT_TRUE(labels_unique(est));
  }
  EXPECT_EQ(run.stats.position_rebinds, 1U) << "tracklet 7 took robot 1 by position";
  // Ground position follows the robot through the outage.
  EXPECT_NEAR(find_robot(run.frames[99], 1)->ground_xy_m.x, 3.99, 0.05);
  EXPECT_NEAR(find_robot(run.frames[99], 1)->ground_xy_m.y, 1.0, 1e-6);
}

TEST(Identifier, PaperModeHasNoPositionFallbackDuringOutage) {
  const Outage run = run_outage(config_for(CostMode::kPaper));
  EXPECT_EQ(tracklet_of(run.frames[30], 1), 0);
  for (int f = 40; f < 100; ++f) {
    EXPECT_EQ(tracklet_of(run.frames[f], 1), -1) << "frame " << f;
    EXPECT_EQ(find_robot(run.frames[f], 1)->state, IdState::kPredicted) << "frame " << f;
  }
  // Back by heading once the buffer holds tau valid pairs again.
  for (int f = 100 + 5; f < 160; ++f) {
    EXPECT_EQ(tracklet_of(run.frames[f], 1), 7) << "frame " << f;
    EXPECT_EQ(tracklet_of(run.frames[f], 2), 1) << "frame " << f;
  }
}

// ---- long occlusion and re-identification --------------------------------------

struct Reid {
  std::vector<std::vector<RobotEstimate>> frames;
  IdentifierStats stats;
};

// Robot 1 is occluded from frame 40 for 4 s; its tracklet 0 coasts for 20 frames
// and is deleted at frame 60 (a tracklet lives 1 s without detections). The
// robot reappears at frame 120, 2.5 m away, as the new tracklet 9. A false
// positive (tracklet 20, headings unlike any robot) shows up during the occlusion.
Reid run_reid(const IdentifierConfig& cfg) {
  ScriptedLookup lookup = two_robot_lookup(0.5, -2.0);
  Identifier ident(cfg);
  ScriptedTracks tracks(5);
  Reid out;
  for (int f = 0; f < 200; ++f) {
    if (f < 40) {
      tracks.see(0, f, {3.0, 1.0}, 0.5);
    } else if (f < 60) {
      tracks.miss(0, f);
    } else if (f == 60) {
      tracks.remove(0);
    }
    if (f >= 120) tracks.see(9, f, {5.0, 2.5}, 0.5);
    if (f >= 70 && f < 100) tracks.see(20, f, {4.0, 0.0}, 2.5);
    if (f == 100) tracks.remove(20);
    tracks.see(1, f, {3.5, -1.0}, -2.0);
    out.frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
  }
  out.stats = ident.stats();
  return out;
}

TEST(Identifier, RobotOccludedLongerThanATrackletLivesIsReidentifiedByHeading) {
  const IdentifierConfig cfg = base_config();
  const Reid run = run_reid(cfg);
  for (int f = 10; f < 200; ++f) {
    const auto& est = run.frames[f];
    const RobotEstimate& r1 = *find_robot(est, 1);
    EXPECT_EQ(tracklet_of(est, 2), 1) << "frame " << f;
    EXPECT_TRUE(labels_unique(est));
    if (f < 40) {
      EXPECT_EQ(r1.tracklet_id, 0) << "frame " << f;
      EXPECT_EQ(r1.state, IdState::kIdentified);
    } else if (f < 120 + cfg.tau_frames - 1) {
      EXPECT_EQ(r1.state, IdState::kPredicted) << "frame " << f;
      EXPECT_NE(r1.tracklet_id, 20) << "false positive must not take the label, frame " << f;
      EXPECT_NE(r1.tracklet_id, 9) << "not before tau heading pairs, frame " << f;
      EXPECT_EQ(r1.last_seen_ns, stamp_of(39));
      EXPECT_NEAR(r1.ground_xy_m.x, 3.0, 1e-6);
    } else {
      EXPECT_EQ(r1.tracklet_id, 9) << "frame " << f;
      EXPECT_EQ(r1.state, IdState::kIdentified);
    }
  }
  EXPECT_EQ(run.stats.heading_bindings, 3U);
  EXPECT_EQ(run.stats.position_rebinds, 0U);
  // After re-identification the filter restarted at the new place.
  EXPECT_NEAR(find_robot(run.frames[199], 1)->ground_xy_m.x, 5.0, 1e-6);
}

TEST(Identifier, LabelMemoryExpiresToLostButHeadingStillReidentifies) {
  IdentifierConfig cfg = base_config();
  cfg.label_memory_s = 2.0;
  const Reid run = run_reid(cfg);
  EXPECT_EQ(find_robot(run.frames[70], 1)->state, IdState::kPredicted);
  EXPECT_EQ(find_robot(run.frames[100], 1)->state, IdState::kLost);
  EXPECT_EQ(run.stats.lost_events, 1U);
  EXPECT_EQ(tracklet_of(run.frames[130], 1), 9);
  EXPECT_EQ(find_robot(run.frames[130], 1)->state, IdState::kIdentified);
}

// ---- side by side, same heading --------------------------------------------------

TEST_P(BothModes, SideBySideWithSameHeadingKeepLabelsByPosition) {
  ScriptedLookup lookup;
  lookup.listed = {1, 2};
  lookup.streams[1] = [](int f) { return f < 30 ? 0.0 : 1.0; };
  lookup.streams[2] = [](int f) { return f < 30 ? 2.0 : 1.02; };
  Identifier ident(config_for(GetParam()));
  ScriptedTracks tracks(99);
  for (int f = 0; f < 150; ++f) {
    const double x = 3.0 + 0.02 * f;
    tracks.see(0, f, {x, 0.15}, lookup.streams[1](f), 0.3);
    tracks.see(1, f, {x, -0.15}, lookup.streams[2](f), 0.3);
    const auto& est = ident.update(tracks.list(), lookup, stamp_of(f));
    if (f < 10) continue;
    EXPECT_EQ(tracklet_of(est, 1), 0) << "frame " << f;
    EXPECT_EQ(tracklet_of(est, 2), 1) << "frame " << f;
  }
  EXPECT_EQ(ident.stats().label_changes, 2U);
}

// ---- spoofed / unknown robot ids ---------------------------------------------------

TEST(Identifier, SpoofedRobotIdChangesNoIdentity) {
  const ScriptedLookup clean = two_robot_lookup(0.2, 1.9);
  const Crossing base = run_crossing(base_config(), clean, true);

  // A sender claiming id 99 broadcasts exactly robot 1's headings.
  ScriptedLookup spoofed = clean;
  spoofed.streams[99] = clean.streams.at(1);

  // (a) The receiver filtered it: the lookup does not list 99. The identifier
  //     never even asks for it.
  const Crossing filtered = run_crossing(base_config(), spoofed, true);
  EXPECT_EQ(spoofed.queried.count(99), 0U);

  // (b) The lookup lists it, but robot_ids names the team.
  spoofed.listed = {1, 2, 99};
  IdentifierConfig team = base_config();
  team.robot_ids = {1, 2};
  const Crossing listed = run_crossing(team, spoofed, true);
  EXPECT_EQ(spoofed.queried.count(99), 0U);
  EXPECT_EQ(listed.stats.ignored_robot_ids, listed.frames.size());

  for (std::size_t f = 0; f < base.frames.size(); ++f) {
    for (const auto* run : {&filtered, &listed}) {
      ASSERT_EQ(run->frames[f].size(), 2U);
      EXPECT_EQ(tracklet_of(run->frames[f], 1), tracklet_of(base.frames[f], 1)) << f;
      EXPECT_EQ(tracklet_of(run->frames[f], 2), tracklet_of(base.frames[f], 2)) << f;
    }
  }
}

TEST(Identifier, ConfiguredTeamIsReportedEvenWhenNeverHeard) {
  IdentifierConfig cfg = base_config();
  cfg.robot_ids = {3, 1, 2};
  Identifier ident(cfg);
  ScriptedLookup lookup = two_robot_lookup(0.0, 2.0);
  lookup.listed = {2, 1, 7};  // 7: not in the team
  ScriptedTracks tracks(1);
  for (int f = 0; f < 10; ++f) {
    tracks.see(0, f, {3.0, 0.5}, 0.0);
    tracks.see(1, f, {3.0, -0.5}, 2.0);
    tracks.see(2, f, {4.0, 0.0}, 1.0);  // robot 3 is seen but never broadcasts
    ident.update(tracks.list(), lookup, stamp_of(f));
  }
  const auto& est = ident.estimates();
  ASSERT_EQ(est.size(), 3U);
  EXPECT_EQ(est[2].robot_id, 3);
  EXPECT_EQ(est[2].state, IdState::kLost);
  EXPECT_EQ(est[2].tracklet_id, -1);
  EXPECT_EQ(tracklet_of(est, 1), 0);
  EXPECT_EQ(tracklet_of(est, 2), 1);
  EXPECT_EQ(ident.robot_for_tracklet(2), -1);
  EXPECT_EQ(ident.stats().ignored_robot_ids, 10U);
  EXPECT_EQ(lookup.queried.count(7), 0U);
}

// ---- estimates: filtering, prediction, state ---------------------------------------

TEST(Identifier, GroundPositionIsFirstOrderLowPass) {
  IdentifierConfig cfg = base_config();  // position_time_constant_s = 0.2, 20 fps
  const ScriptedLookup lookup = constant_lookup(1, 0.3);
  Identifier ident(cfg);
  ScriptedTracks tracks(3);
  for (int f = 0; f < 20; ++f) {
    tracks.see(0, f, {3.0, 1.0}, 0.3);
    ident.update(tracks.list(), lookup, stamp_of(f));
  }
  EXPECT_NEAR(find_robot(ident.estimates(), 1)->ground_xy_m.x, 3.0, 1e-12);
  for (int f = 20; f < 24; ++f) {
    tracks.see(0, f, {3.5, 1.0}, 0.3);
    ident.update(tracks.list(), lookup, stamp_of(f));
  }
  // 4 frames of 50 ms = one time constant: 1 - 1/e of the step.
  EXPECT_NEAR(find_robot(ident.estimates(), 1)->ground_xy_m.x, 3.5 - 0.5 * std::exp(-1.0), 1e-9);
  EXPECT_NEAR(find_robot(ident.estimates(), 1)->ground_xy_m.y, 1.0, 1e-12);
}

TEST(Identifier, VelocityIsEstimatedAndUsedToPredictAnOccludedRobot) {
  IdentifierConfig cfg = base_config();
  cfg.max_prediction_s = 0.5;
  const ScriptedLookup lookup = constant_lookup(1, 0.3);
  Identifier ident(cfg);
  ScriptedTracks tracks(3);
  for (int f = 0; f < 80; ++f) {
    tracks.see(0, f, {2.0 + 0.01 * f, 1.0}, 0.3);  // 0.2 m/s forward
    ident.update(tracks.list(), lookup, stamp_of(f));
  }
  const RobotEstimate seen = *find_robot(ident.estimates(), 1);
  EXPECT_NEAR(seen.velocity_m_s.x, 0.2, 0.005);
  EXPECT_NEAR(seen.velocity_m_s.y, 0.0, 1e-9);
  tracks.remove(0);
  for (int f = 80; f < 100; ++f) ident.update(tracks.list(), lookup, stamp_of(f));
  const RobotEstimate predicted = *find_robot(ident.estimates(), 1);
  EXPECT_EQ(predicted.state, IdState::kPredicted);
  EXPECT_EQ(predicted.tracklet_id, -1);
  // Predicted for at most max_prediction_s (0.5 s) beyond the last filter update.
  EXPECT_NEAR(predicted.ground_xy_m.x, seen.ground_xy_m.x + seen.velocity_m_s.x * 0.5, 1e-9);
  EXPECT_LT(predicted.confidence, seen.confidence);
}

TEST(Identifier, TrackletWithTooFewHeadingsIsNotLabelledInPaperMode) {
  Identifier ident(config_for(CostMode::kPaper));
  const ScriptedLookup lookup = two_robot_lookup(0.0, 2.0);
  ScriptedTracks tracks(1);
  for (int f = 0; f < 8; ++f) {
    tracks.see(0, f, {3.0, 0.5}, 0.0);
    tracks.see(1, f, {3.0, -0.5}, std::nullopt);  // no heading ever: D = 0 < tau
    const auto& est = ident.update(tracks.list(), lookup, stamp_of(f));
    EXPECT_EQ(tracklet_of(est, 1), f < 4 ? -1 : 0) << "tau = 5: labelled from the 5th frame";
    EXPECT_EQ(tracklet_of(est, 2), -1);
    EXPECT_EQ(ident.robot_for_tracklet(1), -1);
  }
  EXPECT_EQ(ident.robot_for_tracklet(0), 1);
  EXPECT_DOUBLE_EQ(ident.last_cost()(1, 0), kNoEvidenceCost);
}

// ---- reachability gate -----------------------------------------------------------

TEST(Reachable, DistanceWithinWalkPlusMarginsOnly) {
  // 0.5 m/s for 2 s = 1 m, + 0.5 m + 0.1 x the seen point's range (about 3.5 m) = 1.85 m.
  const cv::Point2d from(3.0, 0.0);
  EXPECT_TRUE(reachable(from, {3.0, 1.79}, 2.0, 0.5, 0.5, 0.1));
  EXPECT_FALSE(reachable(from, {3.0, 1.9}, 2.0, 0.5, 0.5, 0.1));
  EXPECT_FALSE(reachable(from, {3.0, 1.2}, 0.0, 0.5, 0.5, 0.1)) << "no time: margins only";
  EXPECT_TRUE(reachable(from, {3.0, 0.7}, -1.0, 0.5, 0.5, 0.1)) << "negative time counts as 0";
  EXPECT_TRUE(reachable(from, {30.0, 30.0}, 0.0, 0.0, 0.0, 0.0)) << "speed 0: gate off";
}

// Robot 1 is seen at (3, 1) until frame 40 and then hidden; from frame 45 an opponent
// (tracklet 5) stands 3 m away at (3, -2) facing exactly as robot 1 broadcasts. From
// frame 80 robot 1 is seen again near where it was (tracklet 9).
std::vector<std::vector<RobotEstimate>> run_opponent_elsewhere(const IdentifierConfig& cfg) {
  const ScriptedLookup lookup = constant_lookup(1, 0.8);
  Identifier ident(cfg);
  ScriptedTracks tracks(3);
  std::vector<std::vector<RobotEstimate>> frames;
  for (int f = 0; f < 120; ++f) {
    if (f < 40) tracks.see(0, f, {3.0, 1.0}, 0.8);
    if (f == 40) tracks.remove(0);
    if (f >= 45) tracks.see(5, f, {3.0, -2.0}, 0.8);
    if (f >= 80) tracks.see(9, f, {3.1, 1.2}, 0.8);
    frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
  }
  return frames;
}

TEST(Identifier, OpponentFarFromAHiddenRobotDoesNotTakeItsLabel) {
  IdentifierConfig cfg = base_config();
  const auto ungated = run_opponent_elsewhere(cfg);
  EXPECT_EQ(tracklet_of(ungated[70], 1), 5) << "without the gate the heading match wins";

  cfg.max_robot_speed_mps = 0.6;
  const auto gated = run_opponent_elsewhere(cfg);
  for (int f = 45; f < 80; ++f) EXPECT_NE(tracklet_of(gated[f], 1), 5) << "frame " << f;
  EXPECT_EQ(tracklet_of(gated[110], 1), 9) << "the robot itself, back near its place";
}

// ---- ambiguity rule ---------------------------------------------------------------

TEST(Unambiguous, MarginAgainstTheRowAndTheColumn) {
  Eigen::MatrixXd g(2, 3);
  g << 0.10, 0.32, 0.18,  //
      0.40, 0.20, 0.50;
  EXPECT_TRUE(unambiguous(g, 0, 0, 0.05));
  EXPECT_FALSE(unambiguous(g, 0, 0, 0.1)) << "robot 2 fits tracklet 0 within 0.08";
  EXPECT_TRUE(unambiguous(g, 1, 1, 0.1));
  EXPECT_FALSE(unambiguous(g, 1, 1, 0.2)) << "tracklet 0 fits robot 1 within 0.12";
  EXPECT_TRUE(unambiguous(g, 0, 1, 0.0)) << "margin 0: off";
}

// One tracklet in view; teammates 1 and 2 broadcast headings `h1` and `h2` and the
// tracklet faces as robot 1.
std::vector<std::vector<RobotEstimate>> run_one_in_view(double h2, double margin) {
  ScriptedLookup lookup = two_robot_lookup(0.8, h2);
  IdentifierConfig cfg = base_config();
  cfg.ambiguity_margin = margin;
  Identifier ident(cfg);
  ScriptedTracks tracks(5);
  std::vector<std::vector<RobotEstimate>> frames;
  for (int f = 0; f < 60; ++f) {
    tracks.see(3, f, {3.0, 0.5}, 0.8, 0.05);
    frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
  }
  return frames;
}

TEST(Identifier, AmbiguousHeadingEvidenceBindsNoOne) {
  const auto off = run_one_in_view(0.85, 0.0);
  EXPECT_TRUE(tracklet_of(off[59], 1) == 3 || tracklet_of(off[59], 2) == 3)
      << "margin off: one of the two look-alikes takes the tracklet";
  const auto refused = run_one_in_view(0.85, 0.1);
  for (int f = 0; f < 60; ++f) {
    EXPECT_EQ(tracklet_of(refused[f], 1), -1) << "frame " << f;
    EXPECT_EQ(tracklet_of(refused[f], 2), -1) << "frame " << f;
  }
  const auto clear = run_one_in_view(-2.0, 0.1);
  EXPECT_EQ(tracklet_of(clear[59], 1), 3) << "robot 2 faces elsewhere: robot 1";
  EXPECT_EQ(tracklet_of(clear[59], 2), -1);
}

// ---- team marker ------------------------------------------------------------------

// The only robot in view (tracklet 5) faces exactly as teammate 1 broadcasts; from
// frame 30 it wears the other team's marker (Tracklet::team).
std::vector<std::vector<RobotEstimate>> run_marked_lookalike(TeamVerdict from_frame_30) {
  const ScriptedLookup lookup = constant_lookup(1, 0.8);
  Identifier ident(base_config());
  ScriptedTracks tracks(3);
  std::vector<std::vector<RobotEstimate>> frames;
  for (int f = 0; f < 90; ++f) {
    tracks.see(5, f, {3.0, 0.5}, 0.8);
    if (f >= 30) tracks.set_team(5, from_frame_30);
    frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
  }
  return frames;
}

TEST(Identifier, TrackletWearingTheOtherTeamsMarkerNeverCarriesATeammatesLabel) {
  const auto unknown = run_marked_lookalike(TeamVerdict::kUnknown);
  EXPECT_EQ(tracklet_of(unknown[89], 1), 5) << "an unjudged look-alike takes the label";
  const auto own = run_marked_lookalike(TeamVerdict::kOwn);
  EXPECT_EQ(tracklet_of(own[89], 1), 5);
  const auto marked = run_marked_lookalike(TeamVerdict::kOpponent);
  EXPECT_EQ(tracklet_of(marked[29], 1), 5) << "before the verdict";
  for (int f = 30; f < 90; ++f) EXPECT_NE(tracklet_of(marked[f], 1), 5) << "frame " << f;
}

}  // namespace
}  // namespace twinsight::ident
