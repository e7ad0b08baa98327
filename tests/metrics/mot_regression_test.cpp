// Runs the tracklet layer on the MOTChallenge TUD detections and scores it.
// The sensitivity table around config/track_mot.yaml: `twinsight mot-sensitivity`.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/metrics/mot_tracking.hpp"

namespace twinsight::track {
namespace {

std::string seq_path(const std::string& seq, const std::string& file) {
  return std::string(TWINSIGHT_TEST_DATA_DIR) + "/motchallenge/" + seq + "/" + file;
}

metrics::MotTrackingConfig mot_config() {
  return metrics::parse_mot_tracking_config(
      config::Map::load_file(std::string(TWINSIGHT_SOURCE_DIR) + "/config/track_mot.yaml"));
}

metrics::MotSummary run(const std::string& seq, const TrackerConfig& cfg,
                        const SequenceOptions& opt) {
  const auto res = metrics::track_mot(metrics::read_mot_file(seq_path(seq, "det.txt")), cfg, opt);
  const auto gt = metrics::read_mot_file(seq_path(seq, "gt.txt"));
  return metrics::summarize(metrics::count_mot(gt, res));
}

void print(const char* label, const metrics::MotSummary& s) {
  std::printf("%-28s MOTA %.1f IDF1 %.1f IDSW %d FP %d FN %d\n", label, 100 * s.mota,
              100 * s.idf1, s.counts.num_switches, s.counts.num_false_positives,
              s.counts.num_misses);
}

TEST(MotRegression, TudCampusReachesSortMota) {
  const metrics::MotTrackingConfig cfg = mot_config();
  const metrics::MotSummary s = run("TUD-Campus", cfg.tracker, cfg.sequence);
  print("TUD-Campus track_mot.yaml", s);
  EXPECT_GE(s.mota, 0.627);
}

TEST(MotRegression, TudStadtmitteTracks) {
  const metrics::MotTrackingConfig cfg = mot_config();
  const metrics::MotSummary s = run("TUD-Stadtmitte", cfg.tracker, cfg.sequence);
  print("TUD-Stadtmitte track_mot.yaml", s);
  EXPECT_GT(s.mota, 0.5);
}

TEST(MotRegression, PaperModeRuns) {
  // Same lifecycle and noise, the paper's centre-distance cost.
  metrics::MotTrackingConfig cfg = mot_config();
  cfg.tracker.cost = AssociationCost::kCentreDistance;
  for (const char* seq : {"TUD-Campus", "TUD-Stadtmitte"}) {
    const metrics::MotSummary s = run(seq, cfg.tracker, cfg.sequence);
    print((std::string(seq) + " paper cost").c_str(), s);
    EXPECT_GT(s.mota, 0.55);
  }
}

TEST(MotRegression, BackfillAndLostReportingChangeOutput) {
  metrics::MotTrackingConfig cfg = mot_config();
  const metrics::MotSummary base = run("TUD-Campus", cfg.tracker, cfg.sequence);
  cfg.sequence.backfill_tentative = true;
  cfg.tracker.min_hits_frames = 4;
  const metrics::MotSummary back = run("TUD-Campus", cfg.tracker, cfg.sequence);
  EXPECT_NE(back.counts.num_matches, base.counts.num_matches);
  cfg.sequence.report = ReportPolicy::kConfirmedAndLost;
  const metrics::MotSummary lost = run("TUD-Campus", cfg.tracker, cfg.sequence);
  EXPECT_GT(lost.counts.num_predictions, back.counts.num_predictions);
}

/// The rows with every box twice as large (and twice as far from the origin).
std::vector<metrics::MotRow> doubled(std::vector<metrics::MotRow> rows) {
  for (metrics::MotRow& r : rows) {
    r.left_px *= 2.0;
    r.top_px *= 2.0;
    r.width_px *= 2.0;
    r.height_px *= 2.0;
  }
  return rows;
}

/// The sequence at a twice larger image: detections, ground truth and image size x 2.
metrics::MotSummary run_doubled(const std::string& seq, const metrics::MotTrackingConfig& cfg) {
  track::SequenceOptions opt = cfg.sequence;
  opt.image_size = {2 * opt.image_size.width, 2 * opt.image_size.height};
  const auto dets = doubled(metrics::read_mot_file(seq_path(seq, "det.txt")));
  const auto res = metrics::track_mot(dets, cfg.tracker, opt);
  const auto gt = doubled(metrics::read_mot_file(seq_path(seq, "gt.txt")));
  return metrics::summarize(metrics::count_mot(gt, res));
}

TEST(MotRegression, TrackMotYamlIsScaleFree) {
  // Its lengths are in image heights: the same tracks at twice the image size.
  const metrics::MotTrackingConfig cfg = mot_config();
  metrics::MotTrackingConfig px = cfg;
  px.tracker = resolve_lengths(cfg.tracker, cfg.sequence.image_size);
  px.tracker.image_heights = {};
  for (const char* seq : {"TUD-Campus", "TUD-Stadtmitte"}) {
    SCOPED_TRACE(seq);
    const metrics::MotSummary one = run(seq, cfg.tracker, cfg.sequence);
    const metrics::MotSummary two = run_doubled(seq, cfg);
    EXPECT_EQ(two.counts.num_matches, one.counts.num_matches);
    EXPECT_EQ(two.counts.num_switches, one.counts.num_switches);
    EXPECT_DOUBLE_EQ(two.mota, one.mota);
    EXPECT_DOUBLE_EQ(two.idf1, one.idf1);
    // The same values in pixels, resolved for 480 px, hold at 480 px only.
    EXPECT_DOUBLE_EQ(run(seq, px.tracker, px.sequence).mota, one.mota);
  }
  EXPECT_NE(run_doubled("TUD-Campus", px).mota, run("TUD-Campus", cfg.tracker, cfg.sequence).mota);
}

}  // namespace
}  // namespace twinsight::track
