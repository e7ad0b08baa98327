// `twinsight detect`: runs a cascade (or the HOG+SVM baseline) on images or a
// sequence, prints boxes, and with --eval scores it against gt.csv (issue 4's
// bar: IoU >= 0.5, robots >= 50 % visible, 1..6 m away; false positives per
// 1000 frames; fallen robots detected), with the rule eval::Scorer uses
// (eval/detection_match.hpp), or with --eval LABELS.csv against labelled photos
// (recall, precision, AP at IoU 0.5, ignore boxes honoured: eval/photo_score.hpp).
// --errors lists each miss and false positive. On photos the smallest window
// defaults to the one of a kPhotoMinBoxHPx robot box and the scale step to
// kPhotoScaleFactor (said on stderr).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/detect/baseline.hpp"
#include "twinsight/detect/detector.hpp"
#include "twinsight/detect/labels.hpp"
#include "twinsight/eval/detection_match.hpp"
#include "twinsight/eval/photo_score.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

void detect_usage(std::FILE* out) {
  std::fprintf(
      out,
      "usage: twinsight detect [--model MODEL.yml | --baseline BASELINE.yml]\n"
      "                        (--image FILE... | --data SEQ_DIR) [options]\n"
      "  --model FILE       cascade model (default: the shipped data/models/detector.yml)\n"
      "  --baseline FILE    run the OpenCV HOG+SVM baseline instead\n"
      "  --image FILE...    one or more images (--image may also be repeated)\n"
      "  --config FILE      detector YAML (keys of parse_detector_config)\n"
      "  --min-h PX / --max-h PX / --scale F / --stride N / --roi-v-min PX / --neighbors N\n"
      "  --coarse-stride N / --refine-stages K   coarse-to-fine screening (0: off)\n"
      "  --data SEQ_DIR     every frame with an image; --frames A:B limits the range\n"
      "  --eval             score against gt.csv (with --data); --quiet: no boxes\n"
      "  --eval LABELS.csv  score labelled photos (CSV labels robot|fallen|ignore, docs/detector.md):\n"
      "                     recall, precision, AP at IoU 0.5, recall per box height band\n"
      "  --upscale none|2x  scan a 2x upscaled octave for windows under 0.8 x the model's\n"
      "                     (detector.upscale_octave, default 2x)\n"
      "  --errors           with --eval: print each missed robot and false positive (stderr)\n"
      "  --draw DIR         write images with boxes\n"
      "on photos (--image, --eval LABELS.csv) the smallest window defaults to the one of a\n"
      "24 px robot box (--min-h or the config's min_window_h_px set another)\n"
      "prints: frame x y w h score (one line per detection), then timing (median ms/frame)\n");
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// On photos, robots from this box height are looked for unless a smallest window is given ...
constexpr double kPhotoMinBoxHPx = 24.0;
/// ... with this ratio between window heights unless one is given (docs/detector.md,
/// "Small robots on photos": 1.2 misses more of the 24-40 px robots).
constexpr double kPhotoScaleFactor = 1.1;

/// The smallest window height that finds robot boxes of kPhotoMinBoxHPx with `m`.
double photo_min_window_h(const detect::CascadeModel& m) {
  return detect::box_to_window(m, cv::Rect2f(0.0F, 0.0F, 10.0F, static_cast<float>(kPhotoMinBoxHPx)))
      .height;
}

using Runner = std::function<void(const cv::Mat&, const std::string&, std::vector<Observation>&)>;

void print_photo_errors(const detect::LabeledImage& li, const std::vector<Observation>& obs,
                        const eval::PhotoMatch& m) {
  for (std::size_t i = 0; i < li.robots.size(); ++i) {
    const detect::LabeledBox& l = li.robots[i];
    if (l.label != detect::BoxLabel::kRobot || m.det_of_label[i] >= 0) continue;
    float best = 0.0F;
    for (const Observation& o : obs) best = std::max(best, detect::box_iou(o.box, l.box));
    std::fprintf(stderr, "miss %s box %.0f %.0f %.0f %.0f best_iou %.2f\n", li.path.c_str(),
                 l.box.x, l.box.y, l.box.width, l.box.height, best);
  }
  for (std::size_t j = 0; j < obs.size(); ++j) {
    if (m.det_class[j] == eval::PhotoDetection::kTruePositive) continue;
    const bool fp = m.det_class[j] == eval::PhotoDetection::kFalsePositive;
    std::fprintf(stderr, "%s %s box %.0f %.0f %.0f %.0f score %.2f\n", fp ? "fp" : "ignored",
                 li.path.c_str(), obs[j].box.x, obs[j].box.y, obs[j].box.width, obs[j].box.height,
                 obs[j].score);
  }
}

void print_photo_score(const eval::PhotoScore& s) {
  std::printf("photos %d\nrobots %d\ndetected %d\nrecall %.4f\nfalse_positives %d\n"
              "precision %.4f\nap_iou50 %.4f\nignored_detections %d\nfp_on_fallen %d\n",
              s.photos, s.robots, s.detected, s.recall(), s.false_positives, s.precision(), s.ap(),
              s.ignored, s.on_fallen);
  for (std::size_t b = 0; b < eval::kHeightBands; ++b) {
    const double lo = eval::kHeightBandEdgesPx[b];
    const double hi = eval::kHeightBandEdgesPx[b + 1];
    char band[32];
    if (b + 1 == eval::kHeightBands) {
      std::snprintf(band, sizeof band, "h%.0f_up", lo);
    } else {
      std::snprintf(band, sizeof band, "h%.0f_%.0f", lo, hi);
    }
    const int n = s.band_robots[b];
    std::printf("robots_%s %d\nrecall_%s %.4f\n", band, n, band,
                n > 0 ? static_cast<double>(s.band_detected[b]) / n : 0.0);
  }
}

/// --eval LABELS.csv: every labelled photo through `run`, scored (eval/photo_score.hpp);
/// an unreadable photo is named on stderr and counted. Returns the exit code (1: some unreadable).
int eval_photos(const std::string& csv, const Runner& run, bool errors) {
  const std::vector<detect::LabeledImage> photos = detect::load_csv_labels(csv);
  eval::PhotoScore score;
  int unreadable = 0;
  std::vector<Observation> obs;
  for (const detect::LabeledImage& li : photos) {
    const cv::Mat img = li.image();
    if (img.empty()) {
      std::fprintf(stderr, "twinsight detect: %s: %s: cannot read image\n", csv.c_str(), li.path.c_str());
      ++unreadable;
      continue;
    }
    run(img, li.path, obs);
    const eval::PhotoMatch m = eval::match_photo(li.robots, obs);
    score.add(li.robots, obs, m);
    if (errors) print_photo_errors(li, obs, m);
  }
  print_photo_score(score);
  std::printf("unreadable_photos %d\n", unreadable);
  return unreadable > 0 ? 1 : 0;
}

}  // namespace

int cmd_detect(int argc, char** argv) {
  using namespace twinsight::detect;
  std::string model_path, baseline_path, config_path, data, draw, eval_csv;
  std::vector<std::string> images;
  int first = 0, last = -1;
  bool eval = false, quiet = false, errors = false;
  DetectorConfig dc;
  std::string min_h_flag = "detector.min_window_h_px";          // where the value came from
  bool min_h_given = false;                                     // by --min-h or --config
  bool scale_given = false;                                     // by --scale or --config
  std::vector<std::function<void(DetectorConfig&)>> overrides;  // flags over --config's keys
  const CommandInfo command{"twinsight detect", detect_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--model")) {
      model_path = a.value();
    } else if (a.is("--baseline")) {
      baseline_path = a.value();
    } else if (a.is("--config")) {
      config_path = a.value();
    } else if (a.is("--image")) {
      for (std::string& f : a.values()) images.push_back(std::move(f));
    } else if (a.is("--data")) {
      data = a.value();
    } else if (a.is("--frames")) {
      const std::string r = a.value();
      const auto colon = r.find(':');
      if (colon == std::string::npos) a.bad_value(r, "A:B");
      constexpr int kMin = std::numeric_limits<int>::min(), kMax = std::numeric_limits<int>::max();
      first = static_cast<int>(parse_integer("--frames A", r.substr(0, colon), kMin, kMax));
      last = static_cast<int>(parse_integer("--frames B", r.substr(colon + 1), kMin, kMax));
    } else if (a.is("--eval")) {
      eval = true;
      if (auto csv = a.optional_value()) eval_csv = std::move(*csv);
    } else if (a.is("--upscale")) {
      const bool on = a.choice({"none", "2x"}) == "2x";
      overrides.push_back([on](DetectorConfig& c) {
        c.upscale_octave = on ? UpscaleOctave::kOn : UpscaleOctave::kOff;
      });
    } else if (a.is("--quiet")) {
      quiet = true;
    } else if (a.is("--errors")) {
      errors = true;
    } else if (a.is("--draw")) {
      draw = a.value();
    } else if (a.is("--min-h")) {
      min_h_flag = "--min-h";
      min_h_given = true;
      overrides.push_back([v = a.real(8.0, 10000.0)](DetectorConfig& c) { c.min_window_h_px = v; });
    } else if (a.is("--max-h")) {
      overrides.push_back([v = a.real(8.0, 10000.0)](DetectorConfig& c) { c.max_window_h_px = v; });
    } else if (a.is("--scale")) {
      scale_given = true;
      overrides.push_back([v = a.real(1.01, 4.0)](DetectorConfig& c) { c.scale_factor = v; });
    } else if (a.is("--stride")) {
      overrides.push_back([v = a.integer<int>(1, 64)](DetectorConfig& c) { c.stride_px = v; });
    } else if (a.is("--coarse-stride")) {
      overrides.push_back([v = a.integer<int>(0, 64)](DetectorConfig& c) { c.coarse_stride_px = v; });
    } else if (a.is("--refine-stages")) {
      overrides.push_back([v = a.integer<int>(1, 1000)](DetectorConfig& c) { c.refine_stages = v; });
    } else if (a.is("--roi-v-min")) {
      overrides.push_back([v = a.integer<int>(0, 100000)](DetectorConfig& c) { c.roi_v_min_px = v; });
    } else if (a.is("--neighbors")) {
      overrides.push_back([v = a.integer<int>(1, 1000)](DetectorConfig& c) { c.min_neighbors = v; });
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (images.empty() && data.empty() && eval_csv.empty()) {
    return usage_error(command, "give --image FILE, --data SEQ_DIR or --eval LABELS.csv");
  }
  if (eval && data.empty() && eval_csv.empty()) {
    return usage_error(command, "--eval needs --data SEQ_DIR or a LABELS.csv");
  }
  if (!eval_csv.empty() && (!data.empty() || !images.empty())) {
    return usage_error(command, "--eval LABELS.csv names its photos: give it without --data or --image");
  }
  const bool photos = data.empty();
  try {
    if (!config_path.empty()) {
      const config::Map m = config::Map::load_file(config_path);
      min_h_given = min_h_given || m.has("min_window_h_px");
      scale_given = scale_given || m.has("scale_factor");
      dc = parse_detector_config(m);
    }
  } catch (const std::exception& e) {
    return usage_error(command, e.what());
  }
  for (const auto& set : overrides) set(dc);
  if (!model_path.empty()) dc.model_path = model_path;
  try {
    std::unique_ptr<Detector> cascade;
    std::unique_ptr<BaselineDetector> baseline;
    if (!baseline_path.empty()) {
      auto b = load_baseline(baseline_path);
      if (auto* st = std::get_if<Status>(&b)) {
        std::fprintf(stderr, "twinsight detect: %s\n", st->message.c_str());
        return 1;
      }
      baseline = std::make_unique<BaselineDetector>(std::get<BaselineModel>(b), dc);
      if (const std::string w = clamp_warning(min_h_flag, baseline->min_window_h_clamp()); !w.empty()) {
        std::fprintf(stderr, "twinsight detect: warning: %s (baseline)\n", w.c_str());
      }
    } else {
      auto d = Detector::create(dc);
      if (auto* st = std::get_if<Status>(&d)) {
        std::fprintf(stderr, "twinsight detect: %s\n", st->message.c_str());
        return 1;
      }
      if (photos && !min_h_given) {
        dc.min_window_h_px = photo_min_window_h(std::get<Detector>(d).model());
        min_h_flag = "the photos' smallest window";
        std::fprintf(stderr,
                     "twinsight detect: photos: smallest window %.1f px (robot boxes from %.0f px;"
                     " --min-h sets another)\n",
                     dc.min_window_h_px, kPhotoMinBoxHPx);
      }
      if (photos && !scale_given) {
        dc.scale_factor = kPhotoScaleFactor;
        std::fprintf(stderr, "twinsight detect: photos: scale step %.2f (--scale sets another)\n",
                     dc.scale_factor);
      }
      if (photos) d = Detector(std::get<Detector>(d).model(), dc);
      cascade = std::make_unique<Detector>(std::move(std::get<Detector>(d)));
      if (const std::string w = clamp_warning(min_h_flag, cascade->min_window_h_clamp()); !w.empty()) {
        std::fprintf(stderr, "twinsight detect: warning: %s\n", w.c_str());
      }
    }
    auto run = [&](const cv::Mat& img, std::vector<Observation>& obs) {
      if (cascade) {
        cascade->detect(img, obs);
      } else {
        baseline->detect(img, obs);
      }
    };
    std::vector<double> ms;
    std::vector<double> cpu_ms;
    auto thread_cpu_ms = [] {
      timespec t{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
      return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
    };
    if (!draw.empty()) std::filesystem::create_directories(draw);
    auto process = [&](const cv::Mat& img, const std::string& name, std::vector<Observation>& obs) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_ms();
      run(img, obs);
      cpu_ms.push_back(thread_cpu_ms() - c0);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (!quiet) {
        for (const Observation& o : obs) {
          std::printf("%s %.1f %.1f %.1f %.1f %.3f\n", name.c_str(), o.box.x, o.box.y, o.box.width,
                      o.box.height, o.score);
        }
      }
      if (!draw.empty()) {
        cv::Mat vis = img.clone();
        for (const Observation& o : obs) cv::rectangle(vis, o.box, cv::Scalar(0, 0, 255), 2);
        cv::imwrite(draw + "/" + std::filesystem::path(name).stem().string() + ".png", vis);
      }
    };
    if (!eval_csv.empty()) {
      const int rc = eval_photos(eval_csv, process, errors);
      std::fprintf(stderr, "detect: %zu photos, median %.2f ms/photo wall, %.2f ms/photo thread CPU (one thread)\n",
                   ms.size(), median(ms), median(cpu_ms));
      return rc;
    }
    std::vector<Observation> obs;
    for (const auto& path : images) {
      const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
      if (img.empty()) {
        std::fprintf(stderr, "twinsight detect: %s: cannot read image\n", path.c_str());
        return 1;
      }
      process(img, path, obs);
    }
    long long eligible = 0, found = 0, false_pos = 0, false_pos_strict = 0, frames = 0;
    long long fallen_frames = 0, fallen_hit = 0;
    if (!data.empty()) {
      const dataset::Sequence seq = dataset::load_sequence(data);
      const int n = static_cast<int>(seq.frames.size());
      const int end = last < 0 ? n : std::min(last, n);
      if (last > n || first < 0) {
        std::fprintf(stderr, "twinsight detect: warning: --frames %d:%d: %s has frames 0:%d: using %d:%d\n",
                     first, last, data.c_str(), n, std::max(0, first), end);
      }
      for (int f = std::max(0, first); f < end; ++f) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(seq.frame_path(f), ec)) continue;  // --every N sequences
        const cv::Mat img = seq.load_frame(f);
        if (img.empty()) continue;
        char name[16];
        std::snprintf(name, sizeof(name), "%06d", f);
        process(img, name, obs);
        if (!eval) continue;
        ++frames;
        std::vector<cv::Rect2f> boxes;
        boxes.reserve(obs.size());
        for (const Observation& o : obs) boxes.push_back(o.box);
        // The rule eval::Scorer uses too (docs/evaluation.md, "Definitions").
        const eval::FrameMatch m = eval::match_detections(seq.truth[f], boxes);
        eligible += m.eligible;
        found += m.detected;
        false_pos += m.false_positives;
        false_pos_strict += m.false_positives_strict;
        fallen_frames += m.fallen;
        fallen_hit += m.fallen_detected;
        if (!errors) continue;
        const auto& truth = seq.truth[f];
        for (std::size_t i = 0; i < truth.size(); ++i) {
          const auto& t = truth[i];
          if (m.truth_class[i] != eval::TruthClass::kEligible || m.det_of_truth[i] >= 0) continue;
          float best = 0.0F;
          for (const auto& b : boxes) best = std::max(best, box_iou(b, t.box));
          std::fprintf(stderr,
                       "miss %d robot %d box %.0f %.0f %.0f %.0f visible %.2f dist %.2f m"
                       " best_iou %.2f\n",
                       f, t.robot_id, t.box.x, t.box.y, t.box.width, t.box.height,
                       t.visible_fraction, std::hypot(t.ground_xy_m.x, t.ground_xy_m.y), best);
        }
        for (std::size_t j = 0; j < boxes.size(); ++j) {
          if (m.det_class[j] == eval::DetectionClass::kTruePositive) continue;
          const bool fp = m.det_class[j] == eval::DetectionClass::kFalsePositive;
          std::fprintf(stderr, "%s %d box %.0f %.0f %.0f %.0f score %.2f\n",
                       fp ? "fp" : "ignored", f, boxes[j].x, boxes[j].y, boxes[j].width,
                       boxes[j].height, obs[j].score);
        }
      }
    }
    std::fprintf(stderr, "detect: %zu frames, median %.2f ms/frame wall, %.2f ms/frame thread CPU (one thread)\n",
                 ms.size(), median(ms), median(cpu_ms));
    if (eval) {
      std::printf("frames %lld\neligible_robots %lld\ndetected %lld\ndetection_rate %.4f\n"
                  "false_positives %lld\nfp_per_1000_frames %.2f\nfalse_positives_strict %lld\n"
                  "fp_strict_per_1000_frames %.2f\nfallen_robot_frames %lld\n"
                  "fallen_detected_rate %.4f\nmedian_ms_per_frame %.3f\nmedian_cpu_ms_per_frame %.3f\n",
                  frames, eligible, found, eligible ? static_cast<double>(found) / eligible : 0.0,
                  false_pos, frames ? 1000.0 * false_pos / frames : 0.0, false_pos_strict,
                  frames ? 1000.0 * false_pos_strict / frames : 0.0, fallen_frames,
                  fallen_frames ? static_cast<double>(fallen_hit) / fallen_frames : 0.0, median(ms),
                  median(cpu_ms));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight detect: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace twinsight::tools
