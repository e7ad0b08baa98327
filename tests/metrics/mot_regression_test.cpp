// Runs the tracklet layer on the MOTChallenge TUD detections and scores it.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/track/sequence.hpp"

namespace twinsight::track {
namespace {

std::string seq_path(const std::string& seq, const std::string& file) {
  return std::string(TWINSIGHT_TEST_DATA_DIR) + "/motchallenge/" + seq + "/" + file;
}

struct MotSetup {
  TrackerConfig tracker;
  SequenceOptions sequence;
};

MotSetup mot_config() {
  const config::Map m =
      config::Map::load_file(std::string(TWINSIGHT_SOURCE_DIR) + "/config/track_mot.yaml");
  MotSetup s{parse_tracker_config(m.map("tracker")), parse_sequence_options(m.map("mot"))};
  m.finish();
  return s;
}

metrics::MotSummary run(const std::string& seq, const TrackerConfig& cfg,
                        const SequenceOptions& opt) {
  std::vector<BoxDetection> dets;
  for (const metrics::MotRow& r : metrics::read_mot_file(seq_path(seq, "det.txt"))) {
    dets.push_back({r.frame,
                    cv::Rect2f(static_cast<float>(r.left_px), static_cast<float>(r.top_px),
                               static_cast<float>(r.width_px), static_cast<float>(r.height_px)),
                    static_cast<float>(r.conf)});
  }
  std::vector<metrics::MotRow> res;
  for (const TrackedBox& b : track_sequence(dets, cfg, opt)) {
    metrics::MotRow r;
    r.frame = b.frame;
    r.id = b.id;
    r.left_px = b.box.x;
    r.top_px = b.box.y;
    r.width_px = b.box.width;
    r.height_px = b.box.height;
    res.push_back(r);
  }
  const auto gt = metrics::read_mot_file(seq_path(seq, "gt.txt"));
  return metrics::summarize(metrics::count_mot(gt, res));
}

void print(const char* label, const metrics::MotSummary& s) {
  std::printf("%-28s MOTA %.1f IDF1 %.1f IDSW %d FP %d FN %d\n", label, 100 * s.mota,
              100 * s.idf1, s.counts.num_switches, s.counts.num_false_positives,
              s.counts.num_misses);
}

TEST(MotRegression, TudCampusReachesSortMota) {
  const MotSetup cfg = mot_config();
  const metrics::MotSummary s = run("TUD-Campus", cfg.tracker, cfg.sequence);
  print("TUD-Campus track_mot.yaml", s);
  EXPECT_GE(s.mota, 0.627);
}

TEST(MotRegression, TudStadtmitteTracks) {
  const MotSetup cfg = mot_config();
  const metrics::MotSummary s = run("TUD-Stadtmitte", cfg.tracker, cfg.sequence);
  print("TUD-Stadtmitte track_mot.yaml", s);
  EXPECT_GT(s.mota, 0.5);
}

TEST(MotRegression, PaperModeRuns) {
  // Same lifecycle and noise, the paper's centre-distance cost.
  MotSetup cfg = mot_config();
  cfg.tracker.cost = AssociationCost::kCentreDistance;
  for (const char* seq : {"TUD-Campus", "TUD-Stadtmitte"}) {
    const metrics::MotSummary s = run(seq, cfg.tracker, cfg.sequence);
    print((std::string(seq) + " paper cost").c_str(), s);
    EXPECT_GT(s.mota, 0.55);
  }
}

TEST(MotRegression, BackfillAndLostReportingChangeOutput) {
  MotSetup cfg = mot_config();
  const metrics::MotSummary base = run("TUD-Campus", cfg.tracker, cfg.sequence);
  cfg.sequence.backfill_tentative = true;
  cfg.tracker.min_hits_frames = 4;
  const metrics::MotSummary back = run("TUD-Campus", cfg.tracker, cfg.sequence);
  EXPECT_NE(back.counts.num_matches, base.counts.num_matches);
  cfg.sequence.report = ReportPolicy::kConfirmedAndLost;
  const metrics::MotSummary lost = run("TUD-Campus", cfg.tracker, cfg.sequence);
  EXPECT_GT(lost.counts.num_predictions, back.counts.num_predictions);
}

}  // namespace
}  // namespace twinsight::track

namespace twinsight::track {
namespace {

// Prints the one-parameter-at-a-time sensitivity of MOTA around
// config/track_mot.yaml (docs/tracking.md). Not a check; run with
//   track_tests --gtest_also_run_disabled_tests --gtest_filter='*Sensitivity*'
TEST(MotRegression, DISABLED_Sensitivity) {
  const MotSetup base = mot_config();
  auto row = [&](const std::string& what, const TrackerConfig& c) {
    std::printf("%-28s Campus %.1f  Stadtmitte %.1f\n", what.c_str(),
                100 * run("TUD-Campus", c, base.sequence).mota,
                100 * run("TUD-Stadtmitte", c, base.sequence).mota);
  };
  row("track_mot.yaml", base.tracker);
  for (double v : {35.0, 40.0, 50.0, 60.0}) {
    TrackerConfig c = base.tracker;
    c.max_distance_px = v;
    row("max_distance_px " + std::to_string(static_cast<int>(v)), c);
  }
  for (int v : {3, 4}) {
    TrackerConfig c = base.tracker;
    c.min_hits_frames = v;
    row("min_hits_frames " + std::to_string(v), c);
  }
  for (int v : {8, 10, 20}) {
    TrackerConfig c = base.tracker;
    c.max_misses_frames = v;
    row("max_misses_frames " + std::to_string(v), c);
  }
  for (double v : {3.0, 7.0, 10.0}) {
    TrackerConfig c = base.tracker;
    c.noise.measurement_noise_px = v;
    row("measurement_noise_px " + std::to_string(static_cast<int>(v)), c);
  }
  for (double v : {100.0, 1000.0, 3000.0}) {
    TrackerConfig c = base.tracker;
    c.noise.jerk_psd_px2_s5 = v;
    row("jerk_psd_px2_s5 " + std::to_string(static_cast<int>(v)), c);
  }
  for (double v : {0.3, 0.6}) {
    TrackerConfig c = base.tracker;
    c.size_smoothing = v;
    row("size_smoothing " + std::to_string(v).substr(0, 4), c);
  }
  for (double v : {0.0, 0.2}) {
    TrackerConfig c = base.tracker;
    c.min_iou = v;
    row("min_iou " + std::to_string(v).substr(0, 3), c);
  }
  {
    TrackerConfig c = base.tracker;
    c.min_hits_far_frames = 2;
    row("min_hits_far_frames 2", c);
  }
}

}  // namespace
}  // namespace twinsight::track
