// `twinsight train-detector`: trains the HOG AdaBoost cascade (and optionally
// the OpenCV HOG+SVM baseline) from sequences, CSV labels, TORSO-21
// annotations or procedurally generated scenes. Progress on stderr.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "twinsight/detect/baseline.hpp"
#include "twinsight/detect/labels.hpp"
#include "twinsight/detect/synth.hpp"
#include "twinsight/detect/trainer.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

// The 1, 5 and 15 minute load averages (Linux), for the timing log.
std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (f == nullptr) return "unknown";
  char buf[64] = {0};
  double a = 0, b = 0, c = 0;
  const int n = std::fscanf(f, "%lf %lf %lf", &a, &b, &c);
  std::fclose(f);
  if (n != 3) return "unknown";
  std::snprintf(buf, sizeof(buf), "%.2f %.2f %.2f", a, b, c);
  return buf;
}

struct TrainDetectorArgs {
  std::vector<std::string> seqs, csvs, torsos;
  std::string out, baseline_out;
  int synthetic = 0;
  int frame_step = 1;
  std::string stage_threshold = "hit", negative_reuse = "none", learner = "linear";
  detect::TrainerConfig cfg;
};

/// An int flag of the trainer's config, at least `min`.
CLI::Option* add_at_least(CLI::App& app, const std::string& name, int& v, int min,
                          const std::string& description) {
  return app.add_option(name, v, description)->check(CLI::Range(min, std::numeric_limits<int>::max()));
}

void add_train_detector_options(CLI::App& app, TrainDetectorArgs& a) {
  detect::TrainerConfig& c = a.cfg;
  app.add_option("--data", a.seqs, "sequence folder (docs/sequence_format.md); repeatable")
      ->type_name("SEQ_DIR")->allow_extra_args(false);
  add_at_least(app, "--frame-step", a.frame_step, 1, "use every K-th frame of each sequence");
  app.add_option("--csv", a.csvs, "image_path,x,y,w,h[,label] labels (docs/detector.md); repeatable")
      ->type_name("FILE")->allow_extra_args(false);
  app.add_option("--torso21", a.torsos, "TORSO-21 annotations.yaml; repeatable")
      ->type_name("FILE")->allow_extra_args(false);
  add_at_least(app, "--synthetic", a.synthetic, 0, "add N procedurally drawn scenes (640x360)");
  app.add_option("--out", a.out, "cascade model to write (cv::FileStorage YAML)")
      ->required()->type_name("MODEL.yml");
  app.add_option("--baseline-out", a.baseline_out,
                 "also train the OpenCV HOG + linear SVM baseline on the same crops")->type_name("F");
  add_at_least(app, "--stages", c.stages, 1, "cascade stages");
  add_at_least(app, "--positives", c.positives, 10, "positives per stage");
  add_at_least(app, "--negatives", c.negatives, 10, "negatives per stage");
  app.add_option("--learner", a.learner, "linear (Zhu's 36-D block classifier) or stump")
      ->check(CLI::IsMember({"linear", "stump"}));
  add_at_least(app, "--max-weak", c.max_weak_per_stage, 1, "weak learners per stage at most");
  add_at_least(app, "--min-neg-h", c.min_negative_window_h_px, 1, "smallest mined negative window height, px");
  add_at_least(app, "--max-neg-h", c.max_negative_window_h_px, 1, "largest mined negative window height, px");
  app.add_option("--max-mining-windows", c.max_mining_windows, "windows mining evaluates per stage at most")
      ->check(CLI::Range(std::int64_t{1}, std::numeric_limits<std::int64_t>::max()));
  app.add_option("--stage-threshold", a.stage_threshold,
                 "hit: keep min hit rate; fp: lowest threshold with FP <= 0.5 (hit rate >= the "
                 "minimum, often higher)")
      ->check(CLI::IsMember({"hit", "fp"}));
  app.add_option("--negative-reuse", a.negative_reuse,
                 "carry: a stage's negatives that pass it start the next stage's set "
                 "(bootstrapping); none: all mined anew")
      ->check(CLI::IsMember({"none", "carry"}));
  app.add_option("--shift-px", c.max_shift_px, "jitter augmented positives' centres by +-F base-window px")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--scale-jitter", c.max_scale_jitter, "jitter their size by a factor up to 1 + F")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--time-budget-s", c.max_train_seconds,
                 "stop after S s of boosting/mining, keeping the stages done (0: none)")
      ->check(CLI::NonNegativeNumber);
  add_at_least(app, "--threads", c.threads, 1, "trainer threads");
  app.add_option("--seed", c.seed, "random seed");
}

/// Every labelled image of the flags, and their description for the model's metadata.
std::vector<detect::LabeledImage> load_training_data(const TrainDetectorArgs& a, std::string& description) {
  std::vector<detect::LabeledImage> data;
  auto append = [&](std::vector<detect::LabeledImage> v, const std::string& what) {
    data.insert(data.end(), v.begin(), v.end());
    description += what + " ";
  };
  for (const auto& s : a.seqs) append(detect::load_sequence_labels(s, a.frame_step), "seq:" + s);
  for (const auto& c : a.csvs) append(detect::load_csv_labels(c), "csv:" + c);
  for (const auto& t : a.torsos) append(detect::load_torso21_labels(t), "torso21:" + t);
  if (a.synthetic > 0) {
    detect::SynthOptions o;
    o.size = {640, 360};
    o.robots = 3;
    o.fallen = 1;
    o.min_h_px = 60;
    o.max_h_px = 200;
    std::vector<detect::LabeledImage> scenes;
    for (int i = 0; i < a.synthetic; ++i) scenes.push_back(detect::make_synth_scene(a.cfg.seed * 100000 + i, o));
    append(std::move(scenes), "synthetic:" + std::to_string(a.synthetic));
  }
  return data;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

detect::TrainResult train(const TrainDetectorArgs& a, const std::vector<detect::LabeledImage>& data) {
  std::size_t boxes = 0;
  for (const auto& li : data) boxes += li.robots.size();
  std::fprintf(stderr,
               "train-detector: %zu images, %zu labelled robots, learner %s, seed %llu, "
               "load average %s\n",
               data.size(), boxes, a.cfg.learner == detect::WeakKind::kLinear ? "linear" : "stump",
               static_cast<unsigned long long>(a.cfg.seed), load_average().c_str());
  return detect::train_cascade(data, a.cfg, [](const detect::StageReport& s, int total, double eta) {
    std::fprintf(stderr,
                 "stage %2d/%d  weak %3d  hit %.4f  fp %.3f  accept %.2e  pos %d neg %d"
                 " (carried %d)  scanned %.3g  mining %.1f s  %.1f s  time left ~%.0f s\n",
                 s.stage + 1, total, s.weak, s.hit_rate, s.fp_rate, s.acceptance, s.positives,
                 s.negatives, s.carried_negatives, static_cast<double>(s.scanned_windows),
                 s.mining_seconds, s.seconds, eta);
  });
}

/// The cascade with its metadata, saved to --out; false when it cannot be written.
bool save_model(const TrainDetectorArgs& a, const detect::TrainResult& r, const std::string& description,
                std::chrono::steady_clock::time_point t_start) {
  detect::CascadeModel model = r.model;
  model.metadata["data"] = description;
  model.metadata["frame_step"] = std::to_string(a.frame_step);
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  model.metadata["trained_at"] = stamp;
  model.metadata["wall_seconds_with_loading"] = std::to_string(seconds_since(t_start));
  const Status st = detect::save_cascade(model, a.out);
  if (!st.is_ok()) {
    std::fprintf(stderr, "twinsight train-detector: %s\n", st.message.c_str());
    return false;
  }
  std::fprintf(stderr, "train-detector: %zu stages (%s), %zu blocks, %.1f s -> %s; load average %s\n",
               model.stages.size(), r.stop_reason.c_str(), model.blocks.size(), r.seconds,
               a.out.c_str(), load_average().c_str());
  const double total_s = seconds_since(t_start);
  std::fprintf(stderr, "train-detector: %.1f s wall in all (image loading included)\n", total_s);
  std::printf("stages %zu\ntrain_seconds %.1f\ntotal_seconds %.1f\nstop_reason %s\n",
              model.stages.size(), r.seconds, total_s, r.stop_reason.c_str());
  return true;
}

/// --baseline-out: the HOG+SVM baseline on the same crops; false when it cannot be written.
bool train_baseline(const TrainDetectorArgs& a, const std::vector<detect::LabeledImage>& data) {
  const auto t0 = std::chrono::steady_clock::now();
  const detect::CropSet crops = detect::make_crops(data, a.cfg);
  const detect::BaselineModel bm =
      detect::train_baseline(crops, a.cfg.window_w_px, a.cfg.window_h_px, a.cfg.box_h_px);
  const Status bs = detect::save_baseline(bm, a.baseline_out);
  if (!bs.is_ok()) {
    std::fprintf(stderr, "twinsight train-detector: %s\n", bs.message.c_str());
    return false;
  }
  std::fprintf(stderr, "train-detector: baseline HOG+SVM on %zu+%zu crops, %.1f s -> %s\n",
               crops.positives.size(), crops.negatives.size(), seconds_since(t0),
               a.baseline_out.c_str());
  return true;
}

}  // namespace

int cmd_train_detector(int argc, char** argv) {
  Command app{
      "Trains the HOG AdaBoost cascade detector (and the HOG+SVM baseline) from sequences,\n"
      "CSV labels, TORSO-21 annotations or procedurally drawn scenes. Progress on stderr.",
      "twinsight train-detector"};
  TrainDetectorArgs a;
  add_train_detector_options(app, a);
  if (const auto rc = app.read(argc, argv)) return *rc;
  detect::TrainerConfig& cfg = a.cfg;
  cfg.stage_threshold = a.stage_threshold == "fp" ? detect::StageThreshold::kFpRate
                                                  : detect::StageThreshold::kHitRate;
  cfg.negative_reuse = a.negative_reuse == "carry" ? detect::NegativeReuse::kCarry
                                                   : detect::NegativeReuse::kNone;
  cfg.learner = a.learner == "stump" ? detect::WeakKind::kStump : detect::WeakKind::kLinear;
  if (const std::string w = detect::clamp_warning("--min-neg-h", detect::mining_min_window_h(cfg));
      !w.empty()) {
    std::fprintf(stderr, "train-detector: warning: %s for hard-negative mining\n", w.c_str());
  }
  const auto t_start = std::chrono::steady_clock::now();
  return app.run(1, [&] {
    std::string description;
    const std::vector<detect::LabeledImage> data = load_training_data(a, description);
    const detect::TrainResult r = train(a, data);
    if (!save_model(a, r, description, t_start)) return 1;
    if (!a.baseline_out.empty() && !train_baseline(a, data)) return 1;
    return 0;
  });
}

}  // namespace twinsight::tools
