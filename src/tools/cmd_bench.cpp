// twinsight bench: speed of the detector (ours and the OpenCV HOG+SVM
// baseline, same frames), of heading + foot per detection, and of the whole
// chain per frame (detect -> identify -> pose packet), on one thread.
// Prints medians (--json: as one JSON object); it is a benchmark, not a test.
#include <algorithm>
#include <array>
#include <cstdio>
#include <optional>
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
#include "twinsight/tools/chain_config.hpp"
#include "twinsight/tools/cli.hpp"
#include "twinsight/tools/figures.hpp"

namespace twinsight::tools {
namespace {

using eval::median;
using eval::percentile;
using Json = nlohmann::ordered_json;

struct BenchArgs {
  std::string seq_dir, config_path, baseline_path = "data/models/detector_baseline.yml";
  int max_frames = 100;
  bool json = false;
};

/// One detector's row of the table.
struct DetectorRow {
  double median_ms = 0.0, p90_ms = 0.0, recall = 0.0, fp_per_1000_frames = 0.0;
};

/// The whole chain's timing.
struct ChainTiming {
  std::array<double, static_cast<std::size_t>(pipeline::Step::kCount)> step_median_ms{};
  double median_ms = 0.0, p99_ms = 0.0, per_detection_us = 0.0;
  std::size_t frames_with_detections = 0;
};

struct BenchReport {
  std::size_t frames = 0;
  cv::Size size;
  DetectorRow ours;
  std::optional<DetectorRow> baseline;  ///< Nothing: skipped, for `baseline_skipped`.
  std::string baseline_skipped;
  ChainTiming chain;
};

template <typename D>
DetectorRow run_detector(const D& det, const std::vector<cv::Mat>& frames,
                         const dataset::Sequence& seq) {
  std::vector<double> ms;
  eval::Scorer scorer;
  pipeline::FrameOutput out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const TimeNs t0 = monotonic_now();
    det.detect(frames[i], out.observations);
    ms.push_back(to_seconds(monotonic_now() - t0) * 1e3);
    scorer.add_frame(static_cast<int>(i), seq.truth[i], out, {});
  }
  const eval::Table1 table = scorer.table();
  return {median(ms), percentile(ms, 0.9), table.detection_rate(), table.fp_per_1000_frames()};
}

std::vector<cv::Mat> load_frames(const dataset::Sequence& seq, const BenchArgs& a) {
  std::vector<cv::Mat> frames;
  for (int i = 0; i < static_cast<int>(seq.frames.size()) && i < a.max_frames; ++i) {
    frames.push_back(seq.load_frame(i));
    if (frames.back().empty()) throw std::runtime_error(seq.frame_path(i) + ": cannot read");
  }
  if (frames.empty()) throw std::runtime_error(a.seq_dir + ": no frames");
  return frames;
}

/// 1. Our cascade and the baseline on the same frames.
void time_detectors(const BenchArgs& a, const pipeline::ProcessorConfig& cfg,
                    const std::vector<cv::Mat>& frames, const dataset::Sequence& seq,
                    BenchReport& report) {
  auto made = detect::Detector::create(cfg.detector);
  if (auto* st = std::get_if<Status>(&made)) throw std::runtime_error(st->message);
  const detect::Detector& ours = std::get<detect::Detector>(made);
  if (const std::string w = detect::clamp_warning("detector.min_window_h_px", ours.min_window_h_clamp());
      !w.empty()) {
    std::fprintf(stderr, "twinsight bench: warning: %s\n", w.c_str());
  }
  report.ours = run_detector(ours, frames, seq);
  auto base_model = detect::load_baseline(resolve_data_path(a.baseline_path));
  if (auto* bm = std::get_if<detect::BaselineModel>(&base_model)) {
    const detect::BaselineDetector base(*bm, cfg.detector);
    if (const std::string w = detect::clamp_warning("detector.min_window_h_px", base.min_window_h_clamp());
        !w.empty()) {
      std::fprintf(stderr, "twinsight bench: warning: %s (baseline)\n", w.c_str());
    }
    report.baseline = run_detector(base, frames, seq);
  } else {
    report.baseline_skipped = std::get<Status>(base_model).message;
  }
}

/// 2. The whole chain up to the encoded pose packet; heading + foot per detection.
ChainTiming time_chain(const pipeline::ProcessorConfig& cfg, const net::HeadingStoreConfig& hcfg,
                       const std::vector<cv::Mat>& frames, const dataset::Sequence& seq) {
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
  ChainTiming t;
  for (std::size_t s = 0; s < steps.size(); ++s) t.step_median_ms[s] = median(steps[s]);
  t.median_ms = median(chain_ms);
  t.p99_ms = percentile(chain_ms, 0.99);
  t.per_detection_us = median(per_det_us);
  t.frames_with_detections = per_det_us.size();
  return t;
}

double speed_up(const BenchReport& r) {
  return r.baseline->median_ms / std::max(1e-9, r.ours.median_ms);
}

void print_text(const BenchArgs& a, const BenchReport& r) {
  std::printf("bench: %zu frames of %dx%d from %s (one thread)\n", r.frames, r.size.width,
              r.size.height, a.seq_dir.c_str());
  std::printf("| detector | median ms/frame | p90 ms | recall | FP/1000 frames |\n|---|---|---|---|---|\n");
  std::printf("| cascade (ours) | %.2f | %.2f | %.3f | %.1f |\n", r.ours.median_ms, r.ours.p90_ms,
              r.ours.recall, r.ours.fp_per_1000_frames);
  if (r.baseline) {
    const DetectorRow& b = *r.baseline;
    std::printf("| OpenCV HOG+SVM baseline | %.2f | %.2f | %.3f | %.1f |\n", b.median_ms, b.p90_ms,
                b.recall, b.fp_per_1000_frames);
    std::printf("speed-up (median): %.1fx\n", speed_up(r));
  } else {
    std::printf("baseline: %s (skipped)\n", r.baseline_skipped.c_str());
  }
  std::printf("\n| stage | median ms/frame |\n|---|---|\n");
  for (std::size_t s = 0; s < r.chain.step_median_ms.size(); ++s) {
    std::printf("| %s | %.3f |\n", pipeline::to_string(static_cast<pipeline::Step>(s)),
                r.chain.step_median_ms[s]);
  }
  std::printf("| whole chain + pose packet | %.2f (p99 %.2f) |\n", r.chain.median_ms, r.chain.p99_ms);
  std::printf("heading + foot per detection: median %.1f us (%zu frames with detections)\n",
              r.chain.per_detection_us, r.chain.frames_with_detections);
}

Json detector_json(const DetectorRow& d) {
  return {{"median_ms_per_frame", d.median_ms}, {"p90_ms", d.p90_ms}, {"recall", d.recall},
          {"fp_per_1000_frames", d.fp_per_1000_frames}};
}

void print_json_report(const BenchArgs& a, const BenchReport& r) {
  Json j{{"seq", a.seq_dir}, {"frames", r.frames}, {"width_px", r.size.width},
         {"height_px", r.size.height}, {"cascade", detector_json(r.ours)}};
  if (r.baseline) {
    j["baseline"] = detector_json(*r.baseline);
    j["speed_up_median"] = speed_up(r);
  } else {
    j["baseline_skipped"] = r.baseline_skipped;
  }
  Json stages = Json::object();
  for (std::size_t s = 0; s < r.chain.step_median_ms.size(); ++s) {
    stages[pipeline::to_string(static_cast<pipeline::Step>(s))] = r.chain.step_median_ms[s];
  }
  j["stage_median_ms_per_frame"] = stages;
  j["chain_median_ms"] = r.chain.median_ms;
  j["chain_p99_ms"] = r.chain.p99_ms;
  j["heading_foot_per_detection_median_us"] = r.chain.per_detection_us;
  j["frames_with_detections"] = r.chain.frames_with_detections;
  print_json(j);
}

int run_bench(const BenchArgs& a) {
  ChainConfig chain = load_chain_config(a.config_path);
  pipeline::ProcessorConfig& cfg = chain.processor;
  const dataset::Sequence seq = dataset::load_sequence(a.seq_dir);
  cfg.camera.calibration_file = seq.camera_path();
  const std::vector<cv::Mat> frames = load_frames(seq, a);
  BenchReport report;
  report.frames = frames.size();
  report.size = frames[0].size();
  time_detectors(a, cfg, frames, seq, report);
  if (cfg.identifier.robot_ids.empty()) cfg.identifier.robot_ids = eval::team_of(seq);
  report.chain = time_chain(cfg, chain.heading_store, frames, seq);
  if (a.json) {
    print_json_report(a, report);
  } else {
    print_text(a, report);
  }
  return 0;
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  Command app{
      "Times, on one thread and the same frames: our cascade detector, the OpenCV\n"
      "HOG+SVM baseline, heading + foot per detection, and the whole chain per frame up\n"
      "to the encoded pose packet.",
      "twinsight bench", HelpFlags::kLongOnly};
  BenchArgs a;
  app.add_option("--seq", a.seq_dir, "sequence folder")->required()->type_name("DIR");
  app.add_option("--frames", a.max_frames, "frames timed at most")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  add_config_option(app, a.config_path, "the processor sections and heading_store");
  app.add_option("--baseline", a.baseline_path, "OpenCV HOG+SVM baseline model")
      ->type_name("MODEL");
  app.add_flag("--json", a.json, "print the figures as one JSON object");
  if (const auto rc = app.read(argc, argv)) return *rc;
  cv::setNumThreads(0);  // one thread: OpenCV's own parallel loops off (baseline included)
  return app.run(2, [&] { return run_bench(a); });
}

}  // namespace twinsight::tools
