// `twinsight track --det DET_FILE --out RESULT_FILE [--config FILE] [--fps N]`:
// runs the tracklet layer (track::Tracker) on a MOTChallenge detection file and
// writes MOTChallenge results. The config file has two optional sections,
// `tracker:` (track::parse_tracker_config) and `mot:` (track::parse_sequence_options).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "twinsight/config/reader.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_tracking.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

void track_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: twinsight track --det DET_FILE --out RESULT_FILE [--config FILE] "
               "[--fps N]\n"
               "  Tracks box centres of a MOTChallenge det.txt with the tracklet layer\n"
               "  (Kalman + Hungarian, lazy init/deletion) and writes MOTChallenge results.\n"
               "  --config FILE  YAML with sections 'tracker:' and 'mot:' "
               "(e.g. config/track_mot.yaml)\n"
               "  --fps N        frame rate for the stamps (frame / N s); default 25 or mot.fps\n");
}

}  // namespace

int cmd_track(int argc, char** argv) {
  std::string det_path;
  std::string out_path;
  std::string config_path;
  double fps = 0.0;
  const CommandInfo command{"twinsight track", track_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--det")) {
      det_path = a.value();
    } else if (a.is("--out")) {
      out_path = a.value();
    } else if (a.is("--config")) {
      config_path = a.value();
    } else if (a.is("--fps")) {
      fps = a.real(1e-3, 1e4);  // mot.fps's range
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (det_path.empty() || out_path.empty()) {
    return usage_error(command, "--det and --out are required");
  }
  try {
    metrics::MotTrackingConfig cfg;
    if (!config_path.empty()) {
      cfg = metrics::parse_mot_tracking_config(config::Map::load_file(config_path));
    }
    if (fps > 0.0) cfg.sequence.fps = fps;
    const std::vector<metrics::MotRow> dets = metrics::read_mot_file(det_path);
    const std::vector<metrics::MotRow> rows = metrics::track_mot(dets, cfg.tracker, cfg.sequence);
    metrics::write_mot_file(out_path, rows);
    std::fprintf(stderr, "twinsight track: %zu detections -> %zu result rows in %s\n", dets.size(),
                 rows.size(), out_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight track: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace twinsight::tools
