// The identifier with a real net::HeadingStore behind the identification bar's network:
// 150 +- 50 ms latency (uniform), 20 % loss, sender clock offsets and a 3 s outage
// (docs/identification.md).
// Hand-scripted tracklets (tests/ident/scenario.hpp), fixed seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include "ident/scenario.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/net/heading_store.hpp"

namespace twinsight::ident {
namespace {

using testing::find_robot;
using testing::labels_unique;
using testing::ScriptedTracks;
using testing::stamp_of;
using testing::tracklet_of;

constexpr TimeNs kMs = 1'000'000;

/// The improved identifier tuned for the bar: config/twinsight.yaml's rules with a 15-slot
/// buffer, the lookup's robots, the mean-error gate at 1 rad and no reachability gate.
IdentifierConfig tuned_config() {
  IdentifierConfig c;
  c.robot_ids.clear();
  c.max_mean_heading_error_rad = 1.0;
  c.max_robot_speed_mps = 0.0;
  c.mode = CostMode::kImproved;
  c.buffer_length_frames = 15;
  c.tau_frames = 5;
  c.evidence_time_constant_s = 3.0;
  c.evidence_delay_ms = 250.0;
  c.heading_error_cap_rad = 1.6;
  c.bind_confirm_frames = 3;
  c.stream_lag_ms = 300.0;
  c.stale_heading_gate_rad = 1.0;
  c.encounter_overlap = 0.3;
  return c;
}

/// Broadcast headings of a robot as a function of the (true, local) time in seconds.
using Stream = std::function<double(double t_s)>;

/// Sends every robot's heading at 30 Hz through the bar's network into a HeadingStore:
/// latency uniform in [100, 200] ms, 20 % loss, a per-robot sender clock offset, and an
/// outage window [outage_begin_s, outage_end_s) for all robots. Deterministic (seed).
class BarNetwork {
 public:
  BarNetwork(std::map<int, Stream> streams, double outage_begin_s, double outage_end_s,
             unsigned seed = 31, net::HeadingStoreConfig cfg = {})
      : store(cfg), streams_(std::move(streams)) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    TimeNs offset = 700 * kMs;
    for (const auto& [id, f] : streams_) {
      for (int k = 0; k < 30 * 60; ++k) {  // 60 s
        const double t_s = to_seconds(testing::kT0) + k / 30.0;
        const TimeNs send = from_seconds(t_s);
        const TimeNs latency = from_seconds(0.1 + 0.1 * u(rng));
        const bool lost = u(rng) < 0.2 || (t_s - to_seconds(testing::kT0) >= outage_begin_s &&
                                           t_s - to_seconds(testing::kT0) < outage_end_s);
        if (lost) continue;
        msgs_.push_back({id, send + latency, send + offset, wrap_angle(f(t_s))});
      }
      offset -= 1100 * kMs;  // next robot's clock is behind ours
    }
    std::stable_sort(msgs_.begin(), msgs_.end(),
                     [](const Msg& a, const Msg& b) { return a.recv_ns < b.recv_ns; });
  }

  /// Adds every message that arrived by `now`.
  void deliver_until(TimeNs now) {
    while (next_ < msgs_.size() && msgs_[next_].recv_ns <= now) {
      const Msg& m = msgs_[next_++];
      store.add(m.id, m.recv_ns, m.sender_ns, m.heading_rad);
    }
  }

  net::HeadingStore store;

 private:
  struct Msg {
    int id;
    TimeNs recv_ns, sender_ns;
    double heading_rad;
  };
  std::map<int, Stream> streams_;
  std::vector<Msg> msgs_;
  std::size_t next_ = 0;
};

/// ident::HeadingLookup over a net::HeadingStore (as pipeline::StoreLookup does).
class StoreLookup final : public HeadingLookup {
 public:
  StoreLookup(const net::HeadingStore& s, std::vector<int> ids) : s_(s), ids_(std::move(ids)) {}
  std::vector<int> robots() const override { return ids_; }
  std::optional<double> heading_at(int id, TimeNs t) const override { return s_.heading_at(id, t); }
  bool is_stale(int id, TimeNs now) const override { return s_.is_stale(id, now); }

 private:
  const net::HeadingStore& s_;
  std::vector<int> ids_;
};

struct BarRun;
int switches_of(const BarRun& run, int robot);

double seconds_of(int frame) { return to_seconds(stamp_of(frame)); }

struct BarRun {
  std::vector<std::vector<RobotEstimate>> frames;
  IdentifierStats stats;
  int wrong_frames = 0;  ///< Frames where a seen robot's tracklet carried another id.
  std::map<int, int> switches;
  std::map<int, int> last_label;  ///< Scoring: each robot's label in its last labelled frame.
};

int switches_of(const BarRun& run, int robot) {
  const auto it = run.switches.find(robot);
  return it == run.switches.end() ? 0 : it->second;
}

/// Scores a frame like eval::Scorer: `truth` maps tracklet -> robot for the seen tracklets.
void score(BarRun& run, const std::map<int, int>& truth) {
  std::map<int, int>& last_label = run.last_label;
  const auto& est = run.frames.back();
  bool wrong = false;
  for (const auto& [tracklet, robot] : truth) {
    int label = -1;
    for (const auto& e : est) {
      if (e.tracklet_id == tracklet) label = e.robot_id;
    }
    if (label < 0) continue;
    wrong |= label != robot;
    const auto it = last_label.find(robot);
    if (it != last_label.end() && it->second != label) ++run.switches[robot];
    last_label[robot] = label;
  }
  run.wrong_frames += wrong ? 1 : 0;
}

// ---- outage during a crossing with a tracker swap --------------------------------

// Robot 1 (heading 0.3 rad, turning slowly) and robot 2 (heading 2.2 rad) cross at frame
// 100; the tracker swaps their tracklets there. All streams are down for 3 s from
// frame 160 to 220, and at frame 190 robot 2's tracklet is replaced by a new one at the
// same place (no heading evidence then: position continuity keeps the label).
BarRun run_outage_crossing(const IdentifierConfig& cfg) {
  BarNetwork net({{1, [](double t) { return 0.3 + 0.02 * (t - 1.0); }},
                  {2, [](double) { return 2.2; }}},
                 8.0, 11.0);
  const StoreLookup lookup(net.store, {1, 2});
  Identifier ident(cfg);
  ScriptedTracks tracks(41, 30);
  BarRun run;
  for (int f = 0; f < 300; ++f) {
    const double t = seconds_of(f);
    net.deliver_until(stamp_of(f));
    const double y1 = std::clamp(1.5 - 3.0 * (f - 40) / 120.0, -1.5, 1.5);
    const cv::Point2d p1(3.0, y1), p2(3.4, -y1);
    const double h1 = 0.3 + 0.02 * (t - 1.0), h2 = 2.2;
    const bool swapped = f >= 100;
    const int t_r1 = swapped ? 1 : 0;
    const int t_r2 = swapped ? (f >= 190 ? 9 : 0) : 1;
    if (f == 190) tracks.remove(0);
    tracks.see(t_r1, f, p1, h1, 0.3);
    tracks.see(t_r2, f, p2, h2, 0.3);
    run.frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
    score(run, {{t_r1, 1}, {t_r2, 2}});
  }
  run.stats = ident.stats();
  return run;
}

TEST(IdentifierBarNetwork, IdentitiesHeldThroughAThreeSecondOutageAfterATrackerSwap) {
  const BarRun run = run_outage_crossing(tuned_config());
  for (const auto& est : run.frames) EXPECT_TRUE(labels_unique(est));
  // The swap at frame 100 is undone by heading within buffer + confirmation frames.
  // Tracklet 9 (frame 190) takes robot 2 by position after bind_confirm_frames frames.
  const int rebound = 190 + tuned_config().bind_confirm_frames - 1;
  for (int f = 130; f < 300; ++f) {
    EXPECT_EQ(tracklet_of(run.frames[f], 1), 1) << "frame " << f;
    if (f < 190 || f >= rebound) {
      EXPECT_EQ(tracklet_of(run.frames[f], 2), f >= 190 ? 9 : 0) << "frame " << f;
    } else {
      EXPECT_EQ(tracklet_of(run.frames[f], 2), -1) << "frame " << f;
    }
  }
  // Stale during the outage (after stale_after_ms): labels held by position.
  for (int f = 172; f < 220; ++f) {
    EXPECT_EQ(find_robot(run.frames[f], 1)->state, IdState::kPositionOnly) << "frame " << f;
    EXPECT_EQ(find_robot(run.frames[f], 2)->state,
              f >= 190 && f < rebound ? IdState::kPredicted : IdState::kPositionOnly)
        << "frame " << f;
  }
  // Fresh again after it (the first new datagrams arrive 100-200 ms after its end).
  for (int f = 230; f < 300; ++f) {
    EXPECT_EQ(find_robot(run.frames[f], 1)->state, IdState::kIdentified) << "frame " << f;
  }
  EXPECT_EQ(run.stats.position_rebinds, 1U) << "tracklet 9 took robot 2 by position";
  EXPECT_LE(run.wrong_frames, 30) << "only between the swap and its correction";
  EXPECT_LE(switches_of(run, 1), 2);
  EXPECT_LE(switches_of(run, 2), 2);
}

TEST(IdentifierBarNetwork, PaperModeLosesTheLabelsInTheOutage) {
  IdentifierConfig cfg = tuned_config();
  cfg.mode = CostMode::kPaper;
  const BarRun run = run_outage_crossing(cfg);
  for (int f = 172; f < 220; ++f) {
    EXPECT_EQ(tracklet_of(run.frames[f], 1), -1) << "frame " << f;
    EXPECT_EQ(tracklet_of(run.frames[f], 2), -1) << "frame " << f;
  }
}

// ---- long occlusion and re-identification ------------------------------------------

// Robot 1 (heading -1.0 rad) is hidden from frame 60 for 6 s (120 frames): its tracklet
// coasts 10 frames and is deleted. It reappears at frame 180, 1.8 m away, as tracklet 5.
// Robot 2 (heading 1.5 rad) stays in view as tracklet 1; the network is the bar's, with the
// 3 s outage before the occlusion ends (frames 100-160).
BarRun run_reid(const IdentifierConfig& cfg) {
  BarNetwork net({{1, [](double) { return -1.0; }}, {2, [](double) { return 1.5; }}}, 5.0, 8.0,
                 77);
  const StoreLookup lookup(net.store, {1, 2});
  Identifier ident(cfg);
  ScriptedTracks tracks(42, 30);
  BarRun run;
  for (int f = 0; f < 300; ++f) {
    net.deliver_until(stamp_of(f));
    std::map<int, int> truth{{1, 2}};
    if (f < 60) {
      tracks.see(0, f, {3.0, 1.0}, -1.0, 0.3);
      truth[0] = 1;
    } else if (f < 70) {
      tracks.miss(0, f);
    } else if (f == 70) {
      tracks.remove(0);
    }
    if (f >= 180) {
      tracks.see(5, f, {4.5, 2.0}, -1.0, 0.3);
      truth[5] = 1;
    }
    tracks.see(1, f, {3.5, -1.0}, 1.5, 0.3);
    run.frames.push_back(ident.update(tracks.list(), lookup, stamp_of(f)));
    score(run, truth);
  }
  run.stats = ident.stats();
  return run;
}

TEST(IdentifierBarNetwork, RobotReappearingAfterSixSecondsIsReidentifiedByHeading) {
  const IdentifierConfig cfg = tuned_config();
  const BarRun run = run_reid(cfg);
  for (int f = 20; f < 300; ++f) {
    const auto& est = run.frames[f];
    EXPECT_EQ(tracklet_of(est, 2), 1) << "frame " << f;
    const RobotEstimate& r1 = *find_robot(est, 1);
    if (f < 60) {
      EXPECT_EQ(r1.tracklet_id, 0) << "frame " << f;
    } else if (f < 180) {  // coasting tracklet 0 until it is deleted at frame 70
      EXPECT_EQ(r1.tracklet_id, f < 70 ? 0 : -1) << "frame " << f;
      EXPECT_EQ(r1.state, IdState::kPredicted) << "frame " << f;
    } else if (f >= 200) {
      EXPECT_EQ(r1.tracklet_id, 5) << "frame " << f;
      EXPECT_EQ(r1.state, IdState::kIdentified) << "frame " << f;
    }
  }
  EXPECT_EQ(run.wrong_frames, 0);
  EXPECT_EQ(switches_of(run, 1), 0);
  EXPECT_EQ(switches_of(run, 2), 0);
  EXPECT_EQ(run.stats.position_rebinds, 0U) << "1.8 m away: by heading, not by position";
}

// ---- latency beyond the store's extrapolation ---------------------------------------

TEST(IdentifierBarNetwork, StreamLagKeepsLateButLiveStreamsFresh) {
  net::HeadingStoreConfig hs;
  hs.max_extrapolation_ms = 10.0;  // the frame stamp is almost never covered yet
  for (const double lag_ms : {0.0, 300.0}) {
    BarNetwork net({{1, [](double) { return 0.0; }}, {2, [](double) { return 2.0; }}}, 100.0,
                   100.0, 5, hs);
    const StoreLookup lookup(net.store, {1, 2});
    IdentifierConfig cfg = tuned_config();
    cfg.stream_lag_ms = lag_ms;
    Identifier ident(cfg);
    ScriptedTracks tracks(3, 30);
    int identified = 0;
    for (int f = 0; f < 200; ++f) {
      net.deliver_until(stamp_of(f));
      tracks.see(0, f, {3.0, 1.0}, 0.0, 0.2);
      tracks.see(1, f, {3.0, -1.0}, 2.0, 0.2);
      const auto& est = ident.update(tracks.list(), lookup, stamp_of(f));
      if (f >= 40 && find_robot(est, 1)->state == IdState::kIdentified) ++identified;
      if (f >= 40) {
        EXPECT_NE(tracklet_of(est, 1), 1) << "frame " << f;
      }
    }
    if (lag_ms > 0.0) {
      EXPECT_EQ(identified, 160) << "every frame identified by heading";
    } else {
      EXPECT_LT(identified, 80) << "without the lag most frames lack R_rot[1]";
    }
  }
}

// ---- evidence and confirmation against estimator noise -------------------------------

// Two robots 0.6 rad apart in heading walk side by side; the seen headings carry 0.5 rad
// noise and 10 % front/back flips (pi): labels change often in both variants (the
// evidence is weak); long-term evidence and confirmation change them less.
TEST(IdentifierBarNetwork, LongTermEvidenceAndConfirmationReduceFlips) {
  IdentifierConfig buffer_only = tuned_config();
  buffer_only.evidence_time_constant_s = 0.0;
  buffer_only.bind_confirm_frames = 1;
  int changes[2] = {0, 0};
  for (int variant = 0; variant < 2; ++variant) {
    for (unsigned seed = 0; seed < 10; ++seed) {
      BarNetwork net({{1, [](double) { return 0.4; }}, {2, [](double) { return 1.0; }}}, 100.0,
                     100.0, seed);
      const StoreLookup lookup(net.store, {1, 2});
      Identifier ident(variant == 0 ? buffer_only : tuned_config());
      ScriptedTracks tracks(seed + 100, 30);
      std::mt19937 rng(seed);
      std::bernoulli_distribution flip(0.1);
      for (int f = 0; f < 300; ++f) {
        net.deliver_until(stamp_of(f));
        tracks.see(0, f, {3.0 + 0.005 * f, 0.25}, 0.4 + (flip(rng) ? kPi : 0.0), 0.5);
        tracks.see(1, f, {3.0 + 0.005 * f, -0.25}, 1.0 + (flip(rng) ? kPi : 0.0), 0.5);
        (void)ident.update(tracks.list(), lookup, stamp_of(f));
      }
      changes[variant] += static_cast<int>(ident.stats().label_changes);
    }
  }
  std::printf("side by side, 0.6 rad apart, noisy headings, 10 runs: label changes "
              "buffer-only %d, evidence+confirmation %d (20 = the first bindings only)\n",
              changes[0], changes[1]);
  EXPECT_LT(changes[1], changes[0]);
}

}  // namespace
}  // namespace twinsight::ident
