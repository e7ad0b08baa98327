// `twinsight track`: runs the tracklet layer (track::Tracker) on a MOTChallenge
// detection file and writes MOTChallenge results. The config file has two
// optional sections, `tracker:` (track::parse_tracker_config) and `mot:`
// (track::parse_sequence_options). Frame rate and image size come from, in
// rising precedence: the built-in defaults, the config's `mot:` section, the
// sequence's seqinfo.ini (--seq, --mot-root, or --det SEQ/det/det.txt beside
// SEQ/seqinfo.ini), --fps / --size.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "twinsight/config/reader.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/metrics/mot_layout.hpp"
#include "twinsight/metrics/mot_tracking.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

struct TrackArgs {
  std::string det_path;
  std::string seq_dir;
  std::string out_path;
  std::string mot_root;
  std::string seqmap;
  std::string out_dir;
  std::string config_path;
  double fps = 0.0;     ///< 0: not given.
  cv::Size size{0, 0};  ///< 0 x 0: not given.
  int timing_runs = 0;  ///< > 0: also time the tracklet layer this many times (--time N).
};

/// One sequence to track: detections, its seqinfo.ini (empty: none) and the result file.
struct TrackJob {
  std::string det_path;
  std::string seqinfo_path;
  std::string out_path;
};

/// The config file's sections, then seqinfo.ini, then the flags.
metrics::MotTrackingConfig tracking_config(const metrics::MotTrackingConfig& file_cfg,
                                           const TrackArgs& args, const std::string& seqinfo) {
  metrics::MotTrackingConfig cfg = file_cfg;
  if (!seqinfo.empty()) {
    const metrics::SeqInfo info = metrics::read_seqinfo(seqinfo);
    cfg.sequence.fps = info.frame_rate_hz;
    cfg.sequence.image_size = {info.width_px, info.height_px};
  }
  if (args.fps > 0.0) cfg.sequence.fps = args.fps;
  if (args.size.width > 0) cfg.sequence.image_size = args.size;
  return cfg;
}

/// The jobs of --det, --seq or --mot-root.
std::vector<TrackJob> track_jobs(const TrackArgs& args) {
  if (!args.mot_root.empty()) {
    std::vector<TrackJob> jobs;
    for (const metrics::TrackingFiles& f :
         metrics::list_tracking_sequences(args.mot_root, args.out_dir, args.seqmap)) {
      jobs.push_back({f.det_path, f.seqinfo_path, f.result_path});
    }
    return jobs;
  }
  if (!args.seq_dir.empty()) {
    const std::filesystem::path seq(args.seq_dir);
    return {{(seq / "det" / "det.txt").string(), (seq / "seqinfo.ini").string(), args.out_path}};
  }
  return {{args.det_path, metrics::seqinfo_beside(args.det_path), args.out_path}};
}

/// The tracklet layer's speed on this file: the median over `runs` of the CPU time of
/// track_mot (this thread), as frames per second of the file's frame range.
void print_speed(const TrackJob& job, const std::vector<metrics::MotRow>& dets,
                 const metrics::MotTrackingConfig& cfg, int runs) {
  const auto [lo, hi] = std::minmax_element(
      dets.begin(), dets.end(),
      [](const metrics::MotRow& a, const metrics::MotRow& b) { return a.frame < b.frame; });
  std::vector<double> ms;
  for (int r = 0; r < runs; ++r) {
    const double t0 = thread_cpu_ms();
    (void)metrics::track_mot(dets, cfg.tracker, cfg.sequence);
    ms.push_back(thread_cpu_ms() - t0);
  }
  std::sort(ms.begin(), ms.end());
  const double median_ms = ms[ms.size() / 2];
  const int frames = dets.empty() ? 0 : hi->frame - lo->frame + 1;
  std::fprintf(stderr,
               "twinsight track: %s: tracklet layer %d frames in %.3f ms CPU (median of %d) = "
               "%.0f frames/s\n",
               job.det_path.c_str(), frames, median_ms, runs,
               median_ms > 0.0 ? frames / (median_ms * 1e-3) : 0.0);
}

void run_job(const TrackJob& job, const metrics::MotTrackingConfig& file_cfg,
             const TrackArgs& args) {
  const metrics::MotTrackingConfig cfg = tracking_config(file_cfg, args, job.seqinfo_path);
  const std::vector<metrics::MotRow> dets = metrics::read_mot_file(job.det_path);
  const std::vector<metrics::MotRow> rows = metrics::track_mot(dets, cfg.tracker, cfg.sequence);
  metrics::write_mot_file(job.out_path, rows);
  std::fprintf(stderr,
               "twinsight track: %s: %zu detections -> %zu result rows in %s (%.6g fps, %dx%d%s)\n",
               job.det_path.c_str(), dets.size(), rows.size(), job.out_path.c_str(),
               cfg.sequence.fps, cfg.sequence.image_size.width, cfg.sequence.image_size.height,
               job.seqinfo_path.empty() ? "" : ", seqinfo.ini");
  if (args.timing_runs > 0) print_speed(job, dets, cfg, args.timing_runs);
}

void add_track_options(CLI::App& app, TrackArgs& a) {
  app.add_option("--det", a.det_path,
                 "detections; when it is SEQ/det/det.txt beside SEQ/seqinfo.ini, frame rate and "
                 "image size come from that file")
      ->type_name("DET_FILE");
  app.add_option("--seq", a.seq_dir,
                 "a MOTChallenge sequence folder: SEQ_DIR/det/det.txt, and frameRate, imWidth, "
                 "imHeight from SEQ_DIR/seqinfo.ini")
      ->type_name("SEQ_DIR");
  app.add_option("--out", a.out_path, "result file (--det, --seq)")->type_name("RESULT_FILE");
  app.add_option("--mot-root", a.mot_root,
                 "every DIR/SEQ with det/det.txt and seqinfo.ini (or those of --seqmap FILE), "
                 "each written to RES_DIR/SEQ.txt")
      ->type_name("DIR");
  app.add_option("--seqmap", a.seqmap, "sequences of --mot-root")->type_name("FILE");
  app.add_option("--out-dir", a.out_dir, "result folder (--mot-root)")->type_name("RES_DIR");
  add_config_option(app, a.config_path,
                    "sections 'tracker:' and 'mot:' (e.g. config/track_mot.yaml)");
  app.add_option("--fps", a.fps,
                 "frame rate for the stamps (frame / N s); overrides seqinfo.ini; default 25 or "
                 "mot.fps")
      ->check(CLI::Range(1e-3, 1e4))  // mot.fps's range
      ->default_str("");
  add_size_option(app, "--size", a.size, {1, 1},
                  "image size in px; overrides seqinfo.ini; default 640x480 or mot.image_*_px");
  app.add_option("--time", a.timing_runs,
                 "also run the tracklet layer N more times on each file and print its speed "
                 "(median CPU time, frames/s): a benchmark, not a test")
      ->type_name("N")
      ->check(CLI::Range(0, 1000));
}

/// Empty when the inputs are one of the three forms, else what is wrong.
const char* check_inputs(const TrackArgs& a) {
  const int forms = (a.det_path.empty() ? 0 : 1) + (a.seq_dir.empty() ? 0 : 1) +
                    (a.mot_root.empty() ? 0 : 1);
  if (forms != 1) return "give one of --det, --seq or --mot-root";
  if (a.mot_root.empty()) {
    if (a.out_path.empty() || !a.out_dir.empty() || !a.seqmap.empty()) {
      return "--det and --seq take --out (not --out-dir or --seqmap)";
    }
  } else if (a.out_dir.empty() || !a.out_path.empty()) {
    return "--mot-root takes --out-dir (not --out)";
  }
  return "";
}

}  // namespace

int cmd_track(int argc, char** argv) {
  Command app{
      "Tracks box centres of a MOTChallenge det.txt with the tracklet layer\n"
      "(Kalman + Hungarian, lazy init/deletion) and writes MOTChallenge results:\n"
      "  twinsight track (--det DET_FILE | --seq SEQ_DIR) --out RESULT_FILE [options]\n"
      "  twinsight track --mot-root DIR [--seqmap FILE] --out-dir RES_DIR [options]\n"
      "Prints one line per sequence: detections, result rows, fps and image size used.",
      "twinsight track"};
  TrackArgs args;
  add_track_options(app, args);
  if (const auto rc = app.read(argc, argv, [&] { return check_inputs(args); })) return *rc;
  return app.run(1, [&] {
    metrics::MotTrackingConfig file_cfg;
    if (!args.config_path.empty()) {
      file_cfg = metrics::parse_mot_tracking_config(config::Map::load_file(args.config_path));
    }
    const std::vector<TrackJob> jobs = track_jobs(args);
    if (!args.out_dir.empty()) std::filesystem::create_directories(args.out_dir);
    for (const TrackJob& job : jobs) run_job(job, file_cfg, args);
    return 0;
  });
}

}  // namespace twinsight::tools
