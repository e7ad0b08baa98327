// `twinsight mot-sensitivity`: the one-parameter-at-a-time sensitivity of MOTA
// around config/track_mot.yaml on the MOTChallenge TUD sequences shipped in
// tests/data/motchallenge (docs/tracking.md). A printout, not a check. Rows
// name pixel and frame values at the mot: section's image size and frame rate.
#include <cstdio>
#include <string>
#include <vector>

#include "twinsight/config/reader.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_metrics.hpp"
#include "twinsight/metrics/mot_tracking.hpp"
#include "twinsight/tools/cli.hpp"
#include "twinsight/tools/figures.hpp"

namespace twinsight::tools {
namespace {

double mota(const std::string& dir, const std::string& seq, const track::TrackerConfig& cfg,
            const track::SequenceOptions& opt) {
  const auto res = metrics::track_mot(metrics::read_mot_file(dir + "/" + seq + "/det.txt"), cfg,
                                      opt);
  const auto gt = metrics::read_mot_file(dir + "/" + seq + "/gt.txt");
  return metrics::summarize(metrics::count_mot(gt, res)).mota;
}

/// The config's tracker section with its lengths in pixels (for the mot: image
/// size) and no image-height keys, so the rows below can vary the pixel fields.
track::TrackerConfig pixel_form(const metrics::MotTrackingConfig& base) {
  track::TrackerConfig c = track::resolve_lengths(base.tracker, base.sequence.image_size);
  c.image_heights = {};
  return c;
}

/// One row of the table: MOTA (percent) of a tracker config on both sequences.
struct SensitivityRow {
  std::string what;
  double campus_pct = 0.0;
  double stadtmitte_pct = 0.0;
};

std::vector<SensitivityRow> sensitivity_rows(const std::string& dir,
                                             const metrics::MotTrackingConfig& cfg) {
  std::vector<SensitivityRow> rows;
  auto row = [&](const std::string& what, const track::TrackerConfig& c) {
    rows.push_back({what, 100 * mota(dir, "TUD-Campus", c, cfg.sequence),
                    100 * mota(dir, "TUD-Stadtmitte", c, cfg.sequence)});
  };
  row("track_mot.yaml", cfg.tracker);
  const metrics::MotTrackingConfig base{pixel_form(cfg), cfg.sequence};
  for (double v : {35.0, 40.0, 50.0, 60.0}) {
    track::TrackerConfig c = base.tracker;
    c.max_distance_px = v;
    row("max_distance_px " + std::to_string(static_cast<int>(v)), c);
  }
  for (int v : {3, 4}) {
    track::TrackerConfig c = base.tracker;
    c.min_hits_frames = v;
    row("min_hits_frames " + std::to_string(v), c);
  }
  for (int v : {8, 10, 20}) {
    track::TrackerConfig c = base.tracker;
    c.deletion = track::DeletionRule::kMissedFrames;
    c.max_misses_frames = v;
    row("max_misses_frames " + std::to_string(v), c);
  }
  for (double v : {3.0, 7.0, 10.0}) {
    track::TrackerConfig c = base.tracker;
    c.noise.measurement_noise_px = v;
    row("measurement_noise_px " + std::to_string(static_cast<int>(v)), c);
  }
  for (double v : {100.0, 1000.0, 3000.0}) {
    track::TrackerConfig c = base.tracker;
    c.noise.jerk_psd_px2_s5 = v;
    row("jerk_psd_px2_s5 " + std::to_string(static_cast<int>(v)), c);
  }
  for (double v : {0.3, 0.6}) {
    track::TrackerConfig c = base.tracker;
    c.size_smoothing = v;
    row("size_smoothing " + std::to_string(v).substr(0, 4), c);
  }
  for (double v : {0.0, 0.2}) {
    track::TrackerConfig c = base.tracker;
    c.min_iou = v;
    row("min_iou " + std::to_string(v).substr(0, 3), c);
  }
  track::TrackerConfig c = base.tracker;
  c.min_hits_far_frames = 2;
  row("min_hits_far_frames 2", c);
  return rows;
}

void print_rows(const std::vector<SensitivityRow>& rows, bool json) {
  if (!json) {
    for (const SensitivityRow& r : rows) {
      std::printf("%-28s Campus %.1f  Stadtmitte %.1f\n", r.what.c_str(), r.campus_pct,
                  r.stadtmitte_pct);
    }
    return;
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const SensitivityRow& r : rows) {
    j.push_back({{"config", r.what},
                 {"mota_tud_campus_pct", r.campus_pct},
                 {"mota_tud_stadtmitte_pct", r.stadtmitte_pct}});
  }
  print_json({{"rows", j}});
}

}  // namespace

int cmd_mot_sensitivity(int argc, char** argv) {
  Command app{
      "Prints MOTA (percent) of the tracklet layer on TUD-Campus and TUD-Stadtmitte\n"
      "for the config and for one-parameter changes of its tracker section.",
      "twinsight mot-sensitivity"};
  std::string config_path = std::string(TWINSIGHT_SOURCE_DIR) + "/config/track_mot.yaml";
  std::string data_dir = std::string(TWINSIGHT_SOURCE_DIR) + "/tests/data/motchallenge";
  bool json = false;
  add_config_option(app, config_path, "sections 'tracker:' and 'mot:'");
  app.add_option("--data", data_dir, "folders TUD-Campus, TUD-Stadtmitte with det.txt and gt.txt")
      ->type_name("DIR");
  app.add_flag("--json", json, "print the rows as JSON");
  if (const auto rc = app.read(argc, argv)) return *rc;
  return app.run(1, [&] {
    const metrics::MotTrackingConfig base =
        metrics::parse_mot_tracking_config(config::Map::load_file(config_path));
    print_rows(sensitivity_rows(data_dir, base), json);
    return 0;
  });
}

}  // namespace twinsight::tools
