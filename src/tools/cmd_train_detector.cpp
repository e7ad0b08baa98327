// `twinsight train-detector`: trains the HOG AdaBoost cascade (and optionally
// the OpenCV HOG+SVM baseline) from sequences, CSV labels, TORSO-21
// annotations or procedurally generated scenes. Progress on stderr.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include "twinsight/detect/baseline.hpp"
#include "twinsight/detect/labels.hpp"
#include "twinsight/detect/synth.hpp"
#include "twinsight/detect/trainer.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

void train_detector_usage(std::FILE* out) {
  std::fprintf(out,
      "usage: twinsight train-detector [--data SEQ_DIR]... [--csv LABELS.csv]... [--torso21 FILE]...\n"
      "                                [--synthetic N] --out MODEL.yml [options]\n"
      "  --data SEQ_DIR     sequence folder (docs/sequence_format.md); repeatable\n"
      "  --frame-step K     use every K-th frame of each sequence (default 1)\n"
      "  --csv FILE         image_path,x,y,w,h[,label] labels (docs/detector.md); repeatable\n"
      "  --torso21 FILE     TORSO-21 annotations.yaml; repeatable\n"
      "  --synthetic N      add N procedurally drawn scenes (640x360)\n"
      "  --out FILE         cascade model to write (cv::FileStorage YAML)\n"
      "  --baseline-out F   also train the OpenCV HOG + linear SVM baseline on the same crops\n"
      "  --stages N         cascade stages (default 20)\n"
      "  --positives N      positives per stage (default 500)\n"
      "  --negatives N      negatives per stage (default 1000)\n"
      "  --learner KIND     linear (Zhu's 36-D block classifier, default) | stump\n"
      "  --max-weak N       weak learners per stage at most (default 80)\n"
      "  --min-neg-h PX     smallest mined negative window height (default 104)\n"
      "  --max-neg-h PX     largest mined negative window height (default 600)\n"
      "  --max-mining-windows N  windows mining evaluates per stage at most (default 2000000000)\n"
      "  --stage-threshold hit|fp  hit: keep min hit rate (default); fp: lowest threshold\n"
      "                     with FP <= 0.5 (hit rate >= the minimum, often higher)\n"
      "  --negative-reuse none|carry  carry: a stage's negatives that pass it start the\n"
      "                     next stage's set (bootstrapping); none (default): all mined anew\n"
      "  --shift-px F       jitter augmented positives' centres by +-F base-window px (0)\n"
      "  --scale-jitter F   jitter their size by a factor up to 1 + F (0)\n"
      "  --time-budget-s S  stop after S s of boosting/mining, keeping the stages done (0: none)\n"
      "  --threads N        trainer threads (default 2)\n"
      "  --seed N           random seed (default 1)\n");
}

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

}  // namespace

int cmd_train_detector(int argc, char** argv) {
  using namespace twinsight::detect;
  std::vector<std::string> seqs, csvs, torsos;
  std::string out, baseline_out;
  int synthetic = 0;
  int frame_step = 1;
  TrainerConfig cfg;
  const CommandInfo command{"twinsight train-detector", train_detector_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--data")) {
      seqs.push_back(a.value());
    } else if (a.is("--csv")) {
      csvs.push_back(a.value());
    } else if (a.is("--torso21")) {
      torsos.push_back(a.value());
    } else if (a.is("--synthetic")) {
      synthetic = a.integer<int>(0);
    } else if (a.is("--frame-step")) {
      frame_step = a.integer<int>(1);
    } else if (a.is("--out")) {
      out = a.value();
    } else if (a.is("--baseline-out")) {
      baseline_out = a.value();
    } else if (a.is("--stages")) {
      cfg.stages = a.integer<int>(1);
    } else if (a.is("--positives")) {
      cfg.positives = a.integer<int>(10);
    } else if (a.is("--negatives")) {
      cfg.negatives = a.integer<int>(10);
    } else if (a.is("--max-weak")) {
      cfg.max_weak_per_stage = a.integer<int>(1);
    } else if (a.is("--min-neg-h")) {
      cfg.min_negative_window_h_px = a.integer<int>(1);
    } else if (a.is("--max-neg-h")) {
      cfg.max_negative_window_h_px = a.integer<int>(1);
    } else if (a.is("--max-mining-windows")) {
      cfg.max_mining_windows = a.integer<std::int64_t>(1);
    } else if (a.is("--stage-threshold")) {
      cfg.stage_threshold =
          a.choice({"hit", "fp"}) == "fp" ? StageThreshold::kFpRate : StageThreshold::kHitRate;
    } else if (a.is("--negative-reuse")) {
      cfg.negative_reuse =
          a.choice({"none", "carry"}) == "carry" ? NegativeReuse::kCarry : NegativeReuse::kNone;
    } else if (a.is("--shift-px")) {
      cfg.max_shift_px = a.real(0.0);
    } else if (a.is("--scale-jitter")) {
      cfg.max_scale_jitter = a.real(0.0);
    } else if (a.is("--time-budget-s")) {
      cfg.max_train_seconds = a.real(0.0);
    } else if (a.is("--threads")) {
      cfg.threads = a.integer<int>(1);
    } else if (a.is("--seed")) {
      cfg.seed = a.integer<std::uint64_t>();
    } else if (a.is("--learner")) {
      cfg.learner = a.choice({"linear", "stump"}) == "stump" ? WeakKind::kStump : WeakKind::kLinear;
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (out.empty()) return usage_error(command, "--out MODEL.yml is required");
  if (const std::string w = clamp_warning("--min-neg-h", mining_min_window_h(cfg));
      !w.empty()) {
    std::fprintf(stderr, "train-detector: warning: %s for hard-negative mining\n", w.c_str());
  }
  const auto t_start = std::chrono::steady_clock::now();
  try {
    std::vector<LabeledImage> data;
    std::string description;
    for (const auto& s : seqs) {
      auto v = load_sequence_labels(s, frame_step);
      data.insert(data.end(), v.begin(), v.end());
      description += "seq:" + s + " ";
    }
    for (const auto& c : csvs) {
      auto v = load_csv_labels(c);
      data.insert(data.end(), v.begin(), v.end());
      description += "csv:" + c + " ";
    }
    for (const auto& t : torsos) {
      auto v = load_torso21_labels(t);
      data.insert(data.end(), v.begin(), v.end());
      description += "torso21:" + t + " ";
    }
    if (synthetic > 0) {
      SynthOptions o;
      o.size = {640, 360};
      o.robots = 3;
      o.fallen = 1;
      o.min_h_px = 60;
      o.max_h_px = 200;
      for (int i = 0; i < synthetic; ++i) data.push_back(make_synth_scene(cfg.seed * 100000 + i, o));
      description += "synthetic:" + std::to_string(synthetic) + " ";
    }
    std::size_t boxes = 0;
    for (const auto& li : data) boxes += li.robots.size();
    std::fprintf(stderr,
                 "train-detector: %zu images, %zu labelled robots, learner %s, seed %llu, "
                 "load average %s\n",
                 data.size(), boxes, cfg.learner == WeakKind::kLinear ? "linear" : "stump",
                 static_cast<unsigned long long>(cfg.seed), load_average().c_str());
    const TrainResult r = train_cascade(data, cfg, [](const StageReport& s, int total, double eta) {
      std::fprintf(stderr,
                   "stage %2d/%d  weak %3d  hit %.4f  fp %.3f  accept %.2e  pos %d neg %d"
                   " (carried %d)  scanned %.3g  mining %.1f s  %.1f s  time left ~%.0f s\n",
                   s.stage + 1, total, s.weak, s.hit_rate, s.fp_rate, s.acceptance, s.positives,
                   s.negatives, s.carried_negatives, static_cast<double>(s.scanned_windows),
                   s.mining_seconds, s.seconds, eta);
    });
    CascadeModel model = r.model;
    model.metadata["data"] = description;
    model.metadata["frame_step"] = std::to_string(frame_step);
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    model.metadata["trained_at"] = stamp;
    model.metadata["wall_seconds_with_loading"] = std::to_string(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    const Status st = save_cascade(model, out);
    if (!st.is_ok()) {
      std::fprintf(stderr, "twinsight train-detector: %s\n", st.message.c_str());
      return 1;
    }
    std::fprintf(stderr,
                 "train-detector: %zu stages (%s), %zu blocks, %.1f s -> %s; load average %s\n",
                 model.stages.size(), r.stop_reason.c_str(), model.blocks.size(), r.seconds,
                 out.c_str(), load_average().c_str());
    const double total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::fprintf(stderr, "train-detector: %.1f s wall in all (image loading included)\n", total_s);
    std::printf("stages %zu\ntrain_seconds %.1f\ntotal_seconds %.1f\nstop_reason %s\n",
                model.stages.size(), r.seconds, total_s, r.stop_reason.c_str());
    if (!baseline_out.empty()) {
      const auto t0 = std::chrono::steady_clock::now();
      const CropSet crops = make_crops(data, cfg);
      const BaselineModel bm = train_baseline(crops, cfg.window_w_px, cfg.window_h_px, cfg.box_h_px);
      const Status bs = save_baseline(bm, baseline_out);
      if (!bs.is_ok()) {
        std::fprintf(stderr, "twinsight train-detector: %s\n", bs.message.c_str());
        return 1;
      }
      std::fprintf(stderr, "train-detector: baseline HOG+SVM on %zu+%zu crops, %.1f s -> %s\n",
                   crops.positives.size(), crops.negatives.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                   baseline_out.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight train-detector: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace twinsight::tools
