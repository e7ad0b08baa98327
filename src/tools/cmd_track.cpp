// `twinsight track`: runs the tracklet layer (track::Tracker) on a MOTChallenge
// detection file and writes MOTChallenge results. The config file has two
// optional sections, `tracker:` (track::parse_tracker_config) and `mot:`
// (track::parse_sequence_options). Frame rate and image size come from, in
// rising precedence: the built-in defaults, the config's `mot:` section, the
// sequence's seqinfo.ini (with --seq), --fps / --size.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "twinsight/config/reader.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_layout.hpp"
#include "twinsight/metrics/mot_tracking.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

void track_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: twinsight track (--det DET_FILE | --seq SEQ_DIR) --out RESULT_FILE\n"
               "                       [--config FILE] [--fps N] [--size WxH]\n"
               "  Tracks box centres of a MOTChallenge det.txt with the tracklet layer\n"
               "  (Kalman + Hungarian, lazy init/deletion) and writes MOTChallenge results.\n"
               "  --seq SEQ_DIR  a MOTChallenge sequence folder: SEQ_DIR/det/det.txt, and\n"
               "                 frameRate, imWidth, imHeight from SEQ_DIR/seqinfo.ini\n"
               "  --config FILE  YAML with sections 'tracker:' and 'mot:' "
               "(e.g. config/track_mot.yaml)\n"
               "  --fps N        frame rate for the stamps (frame / N s); default 25 or mot.fps\n"
               "  --size WxH     image size in px (C_max); default 640x480 or mot.image_*_px\n");
}

/// "WxH" with both in [1, 100000].
cv::Size parse_size(ArgReader& a) {
  const std::string v = a.value();
  const auto x = v.find('x');
  if (x == std::string::npos) a.bad_value(v, "WxH, e.g. 1920x1080");
  const auto w = parse_integer("--size", v.substr(0, x), 1, 100000);
  const auto h = parse_integer("--size", v.substr(x + 1), 1, 100000);
  return {static_cast<int>(w), static_cast<int>(h)};
}

struct TrackArgs {
  std::string det_path;
  std::string seq_dir;
  std::string out_path;
  std::string config_path;
  double fps = 0.0;     ///< 0: not given.
  cv::Size size{0, 0};  ///< 0 x 0: not given.
};

/// The config file, then seqinfo.ini, then the flags.
metrics::MotTrackingConfig tracking_config(const TrackArgs& args) {
  metrics::MotTrackingConfig cfg;
  if (!args.config_path.empty()) {
    cfg = metrics::parse_mot_tracking_config(config::Map::load_file(args.config_path));
  }
  if (!args.seq_dir.empty()) {
    const std::string ini = (std::filesystem::path(args.seq_dir) / "seqinfo.ini").string();
    const metrics::SeqInfo info = metrics::read_seqinfo(ini);
    cfg.sequence.fps = info.frame_rate_hz;
    cfg.sequence.image_size = {info.width_px, info.height_px};
  }
  if (args.fps > 0.0) cfg.sequence.fps = args.fps;
  if (args.size.width > 0) cfg.sequence.image_size = args.size;
  return cfg;
}

}  // namespace

int cmd_track(int argc, char** argv) {
  TrackArgs args;
  const CommandInfo command{"twinsight track", track_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--det")) {
      args.det_path = a.value();
    } else if (a.is("--seq")) {
      args.seq_dir = a.value();
    } else if (a.is("--out")) {
      args.out_path = a.value();
    } else if (a.is("--config")) {
      args.config_path = a.value();
    } else if (a.is("--fps")) {
      args.fps = a.real(1e-3, 1e4);  // mot.fps's range
    } else if (a.is("--size")) {
      args.size = parse_size(a);
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (args.det_path.empty() == args.seq_dir.empty() || args.out_path.empty()) {
    return usage_error(command, "give --det or --seq (one of them), and --out");
  }
  if (args.det_path.empty()) {
    args.det_path = (std::filesystem::path(args.seq_dir) / "det" / "det.txt").string();
  }
  try {
    const metrics::MotTrackingConfig cfg = tracking_config(args);
    const std::vector<metrics::MotRow> dets = metrics::read_mot_file(args.det_path);
    const std::vector<metrics::MotRow> rows = metrics::track_mot(dets, cfg.tracker, cfg.sequence);
    metrics::write_mot_file(args.out_path, rows);
    std::fprintf(stderr,
                 "twinsight track: %zu detections -> %zu result rows in %s (%.6g fps, %dx%d)\n",
                 dets.size(), rows.size(), args.out_path.c_str(), cfg.sequence.fps,
                 cfg.sequence.image_size.width, cfg.sequence.image_size.height);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight track: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace twinsight::tools
