// twinsight bench: speed of the detector (ours and the OpenCV HOG+SVM
// baseline, same frames), of heading + foot per detection, and of the whole
// chain per frame (detect -> identify -> pose packet), on one thread.
// Prints medians; it is a benchmark, not a test.
#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "twinsight/core/paths.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/detect/baseline.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/eval/scorer.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/pipeline/frame_processor.hpp"
#include "twinsight/pipeline/pose_builder.hpp"
#include "twinsight/tools/args.hpp"
#include "twinsight/tools/chain_config.hpp"

namespace twinsight::tools {
namespace {

using eval::median;
using eval::percentile;

struct DetectorRun {
  std::vector<double> ms;
  eval::Table1 table;
};

template <typename D>
DetectorRun run_detector(const D& det, const std::vector<cv::Mat>& frames,
                         const dataset::Sequence& seq) {
  DetectorRun r;
  eval::Scorer scorer;
  pipeline::FrameOutput out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const TimeNs t0 = monotonic_now();
    det.detect(frames[i], out.observations);
    r.ms.push_back(to_seconds(monotonic_now() - t0) * 1e3);
    scorer.add_frame(static_cast<int>(i), seq.truth[i], out, {});
  }
  r.table = scorer.table();
  return r;
}

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: twinsight bench --seq DIR [--frames N] [--config FILE] [--baseline MODEL]\n"
               "  Times, on one thread and the same frames: our cascade detector, the OpenCV\n"
               "  HOG+SVM baseline (default data/models/detector_baseline.yml), heading + foot per\n"
               "  detection, and the whole chain per frame up to the encoded pose packet.\n");
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  std::string seq_dir, config_path, baseline_path = "data/models/detector_baseline.yml";
  int max_frames = 100;
  const CommandInfo command{"twinsight bench", usage, HelpFlags::kLongOnly};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--seq")) {
      seq_dir = a.value();
    } else if (a.is("--frames")) {
      max_frames = a.integer<int>(1);
    } else if (a.is("--config")) {
      config_path = a.value();
    } else if (a.is("--baseline")) {
      baseline_path = a.value();
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (seq_dir.empty()) return usage_error(command, "--seq DIR is required");
  cv::setNumThreads(0);  // one thread: OpenCV's own parallel loops off (baseline included)
  try {
    ChainConfig chain = load_chain_config(config_path);
    pipeline::ProcessorConfig& cfg = chain.processor;
    const net::HeadingStoreConfig& hcfg = chain.heading_store;
    const dataset::Sequence seq = dataset::load_sequence(seq_dir);
    cfg.camera.calibration_file = seq.camera_path();
    std::vector<cv::Mat> frames;
    for (int i = 0; i < static_cast<int>(seq.frames.size()) && i < max_frames; ++i) {
      frames.push_back(seq.load_frame(i));
      if (frames.back().empty()) throw std::runtime_error(seq.frame_path(i) + ": cannot read");
    }
    if (frames.empty()) throw std::runtime_error(seq_dir + ": no frames");
    std::printf("bench: %zu frames of %dx%d from %s (one thread)\n", frames.size(),
                frames[0].cols, frames[0].rows, seq_dir.c_str());

    // 1. Detectors on the same frames.
    auto made = detect::Detector::create(cfg.detector);
    if (auto* st = std::get_if<Status>(&made)) throw std::runtime_error(st->message);
    const detect::Detector& ours = std::get<detect::Detector>(made);
    if (const std::string w = detect::clamp_warning("detector.min_window_h_px", ours.min_window_h_clamp());
        !w.empty()) {
      std::fprintf(stderr, "twinsight bench: warning: %s\n", w.c_str());
    }
    const DetectorRun a = run_detector(ours, frames, seq);
    std::printf("| detector | median ms/frame | p90 ms | recall | FP/1000 frames |\n|---|---|---|---|---|\n");
    std::printf("| cascade (ours) | %.2f | %.2f | %.3f | %.1f |\n", median(a.ms), percentile(a.ms, 0.9),
                a.table.detection_rate(), a.table.fp_per_1000_frames());
    auto base_model = detect::load_baseline(resolve_data_path(baseline_path));
    if (auto* bm = std::get_if<detect::BaselineModel>(&base_model)) {
      const detect::BaselineDetector base(*bm, cfg.detector);
      if (const std::string w = detect::clamp_warning("detector.min_window_h_px", base.min_window_h_clamp());
          !w.empty()) {
        std::fprintf(stderr, "twinsight bench: warning: %s (baseline)\n", w.c_str());
      }
      const DetectorRun b = run_detector(base, frames, seq);
      std::printf("| OpenCV HOG+SVM baseline | %.2f | %.2f | %.3f | %.1f |\n", median(b.ms),
                  percentile(b.ms, 0.9), b.table.detection_rate(), b.table.fp_per_1000_frames());
      std::printf("speed-up (median): %.1fx\n", median(b.ms) / std::max(1e-9, median(a.ms)));
    } else {
      std::printf("baseline: %s (skipped)\n", std::get<Status>(base_model).message.c_str());
    }

    // 2. Whole chain, heading + foot per detection.
    if (cfg.identifier.robot_ids.empty()) cfg.identifier.robot_ids = eval::team_of(seq);
    pipeline::FrameProcessor proc(cfg, frames[0].size());
    net::HeadingStore store(hcfg);
    const pipeline::StoreLookup lookup(store, cfg.identifier.robot_ids);
    std::vector<double> chain_ms, per_det_us;
    std::array<std::vector<double>, static_cast<std::size_t>(pipeline::Step::kCount)> steps;
    eval::HeadingFeed feed(seq);
    std::vector<std::uint8_t> buf;
    const std::vector<std::uint8_t> key(32, 0x5A);
    pipeline::FrameOutput out;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const auto& f = seq.frames[i];
      feed.feed_until(f.stamp_ns, store);
      proc.set_camera_pose(eval::camera_pose_of(f), f.observer_heading_rad);
      const TimeNs t0 = monotonic_now();
      proc.process(frames[i], f.stamp_ns, lookup, out);
      pose::PosePacket p = pipeline::build_pose_packet(out, {});
      p.seq = i + 1;
      pose::encode(p, key, buf);
      chain_ms.push_back(to_seconds(monotonic_now() - t0) * 1e3);
      for (std::size_t s = 0; s < steps.size(); ++s) steps[s].push_back(to_seconds(out.step_ns[s]) * 1e3);
      if (!out.observations.empty()) {
        const double us = to_seconds(out.step_ns[static_cast<std::size_t>(pipeline::Step::kHeading)] +
                                     out.step_ns[static_cast<std::size_t>(pipeline::Step::kFoot)]) * 1e6;
        per_det_us.push_back(us / static_cast<double>(out.observations.size()));
      }
    }
    std::printf("\n| stage | median ms/frame |\n|---|---|\n");
    for (std::size_t s = 0; s < steps.size(); ++s) {
      std::printf("| %s | %.3f |\n", pipeline::to_string(static_cast<pipeline::Step>(s)), median(steps[s]));
    }
    std::printf("| whole chain + pose packet | %.2f (p99 %.2f) |\n", median(chain_ms),
                percentile(chain_ms, 0.99));
    std::printf("heading + foot per detection: median %.1f us (%zu frames with detections)\n",
                median(per_det_us), per_det_us.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight bench: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace twinsight::tools
