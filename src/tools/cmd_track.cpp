// `twinsight track --det DET_FILE --out RESULT_FILE [--config FILE] [--fps N]`:
// runs the tracklet layer (track::Tracker) on a MOTChallenge detection file and
// writes MOTChallenge results. The config file has two optional sections,
// `tracker:` (track::parse_tracker_config) and `mot:` (track::parse_sequence_options).
#include <cstdio>
#include <exception>
#include <string>

#include "twinsight/config/reader.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/track/sequence.hpp"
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
    track::TrackerConfig cfg;
    track::SequenceOptions opt;
    if (!config_path.empty()) {
      const config::Map m = config::Map::load_file(config_path);
      cfg = track::parse_tracker_config(m.map("tracker"));
      opt = track::parse_sequence_options(m.map("mot"));
      m.finish();
    }
    if (fps > 0.0) opt.fps = fps;
    std::vector<track::BoxDetection> dets;
    for (const metrics::MotRow& r : metrics::read_mot_file(det_path)) {
      dets.push_back({r.frame,
                      cv::Rect2f(static_cast<float>(r.left_px), static_cast<float>(r.top_px),
                                 static_cast<float>(r.width_px), static_cast<float>(r.height_px)),
                      static_cast<float>(r.conf)});
    }
    std::vector<metrics::MotRow> rows;
    for (const track::TrackedBox& b : track::track_sequence(dets, cfg, opt)) {
      metrics::MotRow r;
      r.frame = b.frame;
      r.id = b.id;
      r.left_px = b.box.x;
      r.top_px = b.box.y;
      r.width_px = b.box.width;
      r.height_px = b.box.height;
      r.conf = b.score;
      rows.push_back(r);
    }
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
