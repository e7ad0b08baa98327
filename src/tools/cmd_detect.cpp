// `twinsight detect`: runs a cascade (or the HOG+SVM baseline) on images or a
// sequence, prints boxes, and with --eval scores it against gt.csv (IoU >= 0.5,
// robots >= 50 % visible, 1..6 m away; false positives per 1000 frames; fallen
// robots detected), with the rule eval::Scorer uses
// (eval/detection_match.hpp), or with --eval LABELS.csv against labelled photos
// (recall, precision, AP at IoU 0.5, ignore boxes honoured: eval/photo_score.hpp).
// --errors lists each miss and false positive; --json prints the figures (and the
// boxes unless --quiet) as one JSON object. On photos the smallest window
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
#include <sstream>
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
#include "twinsight/eval/runner.hpp"
#include "twinsight/tools/cli.hpp"
#include "twinsight/tools/figures.hpp"

namespace twinsight::tools {
namespace {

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

/// The photo score's figures, in the order of the text output.
Figures photo_figures(const eval::PhotoScore& s) {
  Figures f;
  f.add("photos", s.photos);
  f.add("robots", s.robots);
  f.add("detected", s.detected);
  f.add("recall", s.recall(), "%.4f");
  f.add("false_positives", s.false_positives);
  f.add("precision", s.precision(), "%.4f");
  f.add("ap_iou50", s.ap(), "%.4f");
  f.add("ignored_detections", s.ignored);
  f.add("fp_on_fallen", s.on_fallen);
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
    f.add(std::string("robots_") + band, n);
    f.add(std::string("recall_") + band, n > 0 ? static_cast<double>(s.band_detected[b]) / n : 0.0,
          "%.4f");
  }
  return f;
}

struct DetectArgs {
  std::string model_path, baseline_path, config_path, data, draw, eval_csv;
  std::vector<std::string> images;
  int first = 0, last = -1;  ///< --frames A:B; last -1: to the end.
  bool eval = false, quiet = false, errors = false, json = false;
  CLI::Option* eval_option = nullptr;  ///< --eval, given alone or with a LABELS.csv.
  std::string min_h_flag = "detector.min_window_h_px";          ///< Where the value came from.
  bool min_h_given = false;                                     ///< By --min-h or --config.
  bool scale_given = false;                                     ///< By --scale or --config.
  std::vector<std::function<void(detect::DetectorConfig&)>> overrides;  ///< Flags over --config.
};

/// The figures as text, or with the boxes as one JSON object (--json).
void print_figures(const DetectArgs& a, const Figures& f, const nlohmann::ordered_json& boxes) {
  if (!a.json) return f.print_text();
  nlohmann::ordered_json j = f.json();
  if (!a.quiet) j["detections"] = boxes;
  print_json(j);
}

/// --eval LABELS.csv: every labelled photo through `run`, scored (eval/photo_score.hpp);
/// an unreadable photo is named on stderr and counted. Returns the exit code (1: some unreadable).
int eval_photos(const DetectArgs& a, const Runner& run, const nlohmann::ordered_json& boxes) {
  const std::vector<detect::LabeledImage> photos = detect::load_csv_labels(a.eval_csv);
  eval::PhotoScore score;
  int unreadable = 0;
  std::vector<Observation> obs;
  for (const detect::LabeledImage& li : photos) {
    const cv::Mat img = li.image();
    if (img.empty()) {
      std::fprintf(stderr, "twinsight detect: %s: %s: cannot read image\n", a.eval_csv.c_str(),
                   li.path.c_str());
      ++unreadable;
      continue;
    }
    run(img, li.path, obs);
    const eval::PhotoMatch m = eval::match_photo(li.robots, obs);
    score.add(li.robots, obs, m);
    if (a.errors) print_photo_errors(li, obs, m);
  }
  Figures f = photo_figures(score);
  f.add("unreadable_photos", unreadable);
  print_figures(a, f, boxes);
  return unreadable > 0 ? 1 : 0;
}

/// A detector-config flag: its value replaces the field (after --config's keys).
template <typename T>
CLI::Option* add_override(CLI::App& app, DetectArgs& a, const std::string& name,
                          T detect::DetectorConfig::*field, T min, T max,
                          const std::string& description) {
  auto set = [&a, field](T v) {
    a.overrides.push_back([field, v](detect::DetectorConfig& c) { c.*field = v; });
  };
  std::ostringstream shown;  // the built-in default; --config's key comes first
  shown << detect::DetectorConfig{}.*field;
  return app.add_option_function<T>(name, set, description)
      ->check(CLI::Range(min, max))
      ->default_str(shown.str());
}

void add_detector_overrides(CLI::App& app, DetectArgs& a) {
  using C = detect::DetectorConfig;
  add_override(app, a, "--min-h", &C::min_window_h_px, 8.0, 10000.0, "smallest window height, px")
      ->each([&a](const std::string&) {
        a.min_h_flag = "--min-h";
        a.min_h_given = true;
      });
  add_override(app, a, "--max-h", &C::max_window_h_px, 8.0, 10000.0, "largest window height, px");
  add_override(app, a, "--scale", &C::scale_factor, 1.01, 4.0, "ratio between window heights")
      ->each([&a](const std::string&) { a.scale_given = true; });
  add_override(app, a, "--stride", &C::stride_px, 1, 64, "window step, base-window px");
  add_override(app, a, "--coarse-stride", &C::coarse_stride_px, 0, 64,
               "coarse-to-fine screening grid (0: off)");
  add_override(app, a, "--refine-stages", &C::refine_stages, 1, 1000,
               "stages a coarse window must pass to be refined");
  add_override(app, a, "--roi-v-min", &C::roi_v_min_px, 0, 100000, "rows above are not scanned");
  add_override(app, a, "--neighbors", &C::min_neighbors, 1, 1000, "raw windows per detection");
  auto upscale = [&a](const std::string& v) {
    const bool on = v == "2x";
    a.overrides.push_back([on](C& c) {
      c.upscale_octave = on ? detect::UpscaleOctave::kOn : detect::UpscaleOctave::kOff;
    });
  };
  app.add_option_function<std::string>(
         "--upscale", upscale,
         "scan a 2x upscaled octave for windows under 0.8 x the model's "
         "(detector.upscale_octave, default 2x)")
      ->check(CLI::IsMember({"none", "2x"}));
}

void add_detect_options(CLI::App& app, DetectArgs& a) {
  app.add_option("--model", a.model_path,
                 "cascade model (default: the shipped data/models/detector.yml)")
      ->type_name("FILE");
  app.add_option("--baseline", a.baseline_path, "run the OpenCV HOG+SVM baseline instead")
      ->type_name("FILE");
  app.add_option("--image", a.images, "one or more images (--image may also be repeated)")
      ->type_name("FILE");
  add_config_option(app, a.config_path, "detector keys (parse_detector_config)");
  app.add_option("--data", a.data, "every frame with an image of a sequence")->type_name("SEQ_DIR");
  add_int_pair_option(app, "--frames", a.first, a.last, "frames A to B of --data");
  a.eval_option = app.add_option("--eval", a.eval_csv,
                 "alone: score against gt.csv (with --data); with LABELS.csv: score labelled "
                 "photos (CSV labels robot|fallen|ignore, docs/detector.md): recall, precision, "
                 "AP at IoU 0.5, recall per box height band")
      ->expected(0, 1)
      ->type_name("[LABELS.csv]");
  app.add_flag("--quiet", a.quiet, "no boxes");
  app.add_flag("--errors", a.errors, "with --eval: print each missed robot and false positive (stderr)");
  app.add_option("--draw", a.draw, "write images with boxes")->type_name("DIR");
  app.add_flag("--json", a.json, "print the figures (and the boxes unless --quiet) as JSON");
  add_detector_overrides(app, a);
}

/// Empty when the inputs are one of the forms, else what is wrong.
std::string check_inputs(const DetectArgs& a) {
  if (a.images.empty() && a.data.empty() && a.eval_csv.empty()) {
    return "give --image FILE, --data SEQ_DIR or --eval LABELS.csv";
  }
  if (a.eval && a.data.empty() && a.eval_csv.empty()) return "--eval needs --data SEQ_DIR or a LABELS.csv";
  if (!a.eval_csv.empty() && (!a.data.empty() || !a.images.empty())) {
    return "--eval LABELS.csv names its photos: give it without --data or --image";
  }
  return "";
}

/// --config's keys, then the flags over them; throws what the config reader throws.
detect::DetectorConfig detector_config(DetectArgs& a) {
  detect::DetectorConfig dc;
  if (!a.config_path.empty()) {
    const config::Map m = config::Map::load_file(a.config_path);
    a.min_h_given = a.min_h_given || m.has("min_window_h_px");
    a.scale_given = a.scale_given || m.has("scale_factor");
    dc = detect::parse_detector_config(m);
  }
  for (const auto& set : a.overrides) set(dc);
  if (!a.model_path.empty()) dc.model_path = a.model_path;
  return dc;
}

/// The cascade or the baseline, whichever runs.
struct AnyDetector {
  std::unique_ptr<detect::Detector> cascade;
  std::unique_ptr<detect::BaselineDetector> baseline;
  void detect(const cv::Mat& img, std::vector<Observation>& obs) const {
    if (cascade) {
      cascade->detect(img, obs);
    } else {
      baseline->detect(img, obs);
    }
  }
};

void warn_clamp(const std::string& flag, const detect::WindowHeightClamp& clamp, const char* what) {
  if (const std::string w = detect::clamp_warning(flag, clamp); !w.empty()) {
    std::fprintf(stderr, "twinsight detect: warning: %s%s\n", w.c_str(), what);
  }
}

/// On photos: the smallest window of a kPhotoMinBoxHPx box and the photo scale step,
/// unless given.
void photo_defaults(DetectArgs& a, const detect::CascadeModel& model, detect::DetectorConfig& dc) {
  if (!a.min_h_given) {
    dc.min_window_h_px = photo_min_window_h(model);
    a.min_h_flag = "the photos' smallest window";
    std::fprintf(stderr,
                 "twinsight detect: photos: smallest window %.1f px (robot boxes from %.0f px;"
                 " --min-h sets another)\n",
                 dc.min_window_h_px, kPhotoMinBoxHPx);
  }
  if (!a.scale_given) {
    dc.scale_factor = kPhotoScaleFactor;
    std::fprintf(stderr, "twinsight detect: photos: scale step %.2f (--scale sets another)\n",
                 dc.scale_factor);
  }
}

/// The detector to run; a model that cannot be loaded is named on stderr (nothing returned).
std::optional<AnyDetector> make_detector(DetectArgs& a, detect::DetectorConfig dc, bool photos) {
  AnyDetector any;
  if (!a.baseline_path.empty()) {
    auto b = detect::load_baseline(a.baseline_path);
    if (auto* st = std::get_if<Status>(&b)) {
      std::fprintf(stderr, "twinsight detect: %s\n", st->message.c_str());
      return std::nullopt;
    }
    any.baseline = std::make_unique<detect::BaselineDetector>(std::get<detect::BaselineModel>(b), dc);
    warn_clamp(a.min_h_flag, any.baseline->min_window_h_clamp(), " (baseline)");
    return any;
  }
  auto d = detect::Detector::create(dc);
  if (auto* st = std::get_if<Status>(&d)) {
    std::fprintf(stderr, "twinsight detect: %s\n", st->message.c_str());
    return std::nullopt;
  }
  if (photos) {
    photo_defaults(a, std::get<detect::Detector>(d).model(), dc);
    d = detect::Detector(std::get<detect::Detector>(d).model(), dc);
  }
  any.cascade = std::make_unique<detect::Detector>(std::move(std::get<detect::Detector>(d)));
  warn_clamp(a.min_h_flag, any.cascade->min_window_h_clamp(), "");
  return any;
}

/// Runs the detector on one image: timed, its boxes printed (or kept for --json), drawn.
class Processor {
 public:
  Processor(const DetectArgs& a, const AnyDetector& det) : a_(a), det_(det) {
    if (!a.draw.empty()) std::filesystem::create_directories(a.draw);
  }
  void operator()(const cv::Mat& img, const std::string& name, std::vector<Observation>& obs) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    det_.detect(img, obs);
    cpu_ms_.push_back(thread_cpu_ms() - c0);
    ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!a_.quiet) {
      for (const Observation& o : obs) {
        if (a_.json) {
          boxes_.push_back({{"image", name}, {"x", o.box.x}, {"y", o.box.y}, {"w", o.box.width},
                            {"h", o.box.height}, {"score", o.score}});
        } else {
          std::printf("%s %.1f %.1f %.1f %.1f %.3f\n", name.c_str(), o.box.x, o.box.y,
                      o.box.width, o.box.height, o.score);
        }
      }
    }
    if (!a_.draw.empty()) {
      cv::Mat vis = img.clone();
      for (const Observation& o : obs) cv::rectangle(vis, o.box, cv::Scalar(0, 0, 255), 2);
      cv::imwrite(a_.draw + "/" + std::filesystem::path(name).stem().string() + ".png", vis);
    }
  }
  [[nodiscard]] std::size_t count() const { return ms_.size(); }
  [[nodiscard]] double median_ms() const { return eval::median(ms_); }
  [[nodiscard]] double median_cpu_ms() const { return eval::median(cpu_ms_); }
  [[nodiscard]] const nlohmann::ordered_json& boxes() const { return boxes_; }

 private:
  const DetectArgs& a_;
  const AnyDetector& det_;
  std::vector<double> ms_, cpu_ms_;
  nlohmann::ordered_json boxes_ = nlohmann::ordered_json::array();
};

/// Detection counts of --data --eval (the rule of eval::Scorer, docs/evaluation.md).
struct SequenceCounts {
  long long eligible = 0, found = 0, false_pos = 0, false_pos_strict = 0, frames = 0;
  long long fallen_frames = 0, fallen_hit = 0;
  void add(const eval::FrameMatch& m) {
    ++frames;
    eligible += m.eligible;
    found += m.detected;
    false_pos += m.false_positives;
    false_pos_strict += m.false_positives_strict;
    fallen_frames += m.fallen;
    fallen_hit += m.fallen_detected;
  }
};

void print_frame_errors(int f, const std::vector<dataset::RobotTruth>& truth,
                        const std::vector<cv::Rect2f>& boxes, const std::vector<Observation>& obs,
                        const eval::FrameMatch& m) {
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& t = truth[i];
    if (m.truth_class[i] != eval::TruthClass::kEligible || m.det_of_truth[i] >= 0) continue;
    float best = 0.0F;
    for (const auto& b : boxes) best = std::max(best, detect::box_iou(b, t.box));
    std::fprintf(stderr,
                 "miss %d robot %d box %.0f %.0f %.0f %.0f visible %.2f dist %.2f m"
                 " best_iou %.2f\n",
                 f, t.robot_id, t.box.x, t.box.y, t.box.width, t.box.height, t.visible_fraction,
                 std::hypot(t.ground_xy_m.x, t.ground_xy_m.y), best);
  }
  for (std::size_t j = 0; j < boxes.size(); ++j) {
    if (m.det_class[j] == eval::DetectionClass::kTruePositive) continue;
    const bool fp = m.det_class[j] == eval::DetectionClass::kFalsePositive;
    std::fprintf(stderr, "%s %d box %.0f %.0f %.0f %.0f score %.2f\n", fp ? "fp" : "ignored", f,
                 boxes[j].x, boxes[j].y, boxes[j].width, boxes[j].height, obs[j].score);
  }
}

/// --data: every frame with an image in --frames' range; scored with --eval.
SequenceCounts run_sequence(const DetectArgs& a, Processor& process) {
  SequenceCounts counts;
  const dataset::Sequence seq = dataset::load_sequence(a.data);
  const int n = static_cast<int>(seq.frames.size());
  const int end = a.last < 0 ? n : std::min(a.last, n);
  if (a.last > n || a.first < 0) {
    std::fprintf(stderr, "twinsight detect: warning: --frames %d:%d: %s has frames 0:%d: using %d:%d\n",
                 a.first, a.last, a.data.c_str(), n, std::max(0, a.first), end);
  }
  std::vector<Observation> obs;
  for (int f = std::max(0, a.first); f < end; ++f) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(seq.frame_path(f), ec)) continue;  // --every N sequences
    const cv::Mat img = seq.load_frame(f);
    if (img.empty()) continue;
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", f);
    process(img, name, obs);
    if (!a.eval) continue;
    std::vector<cv::Rect2f> boxes;
    boxes.reserve(obs.size());
    for (const Observation& o : obs) boxes.push_back(o.box);
    const eval::FrameMatch m = eval::match_detections(seq.truth[f], boxes);
    counts.add(m);
    if (a.errors) print_frame_errors(f, seq.truth[f], boxes, obs, m);
  }
  return counts;
}

Figures sequence_figures(const SequenceCounts& c, const Processor& p) {
  Figures f;
  f.add("frames", c.frames);
  f.add("eligible_robots", c.eligible);
  f.add("detected", c.found);
  f.add("detection_rate", c.eligible ? static_cast<double>(c.found) / c.eligible : 0.0, "%.4f");
  f.add("false_positives", c.false_pos);
  f.add("fp_per_1000_frames", c.frames ? 1000.0 * c.false_pos / c.frames : 0.0, "%.2f");
  f.add("false_positives_strict", c.false_pos_strict);
  f.add("fp_strict_per_1000_frames", c.frames ? 1000.0 * c.false_pos_strict / c.frames : 0.0, "%.2f");
  f.add("fallen_robot_frames", c.fallen_frames);
  f.add("fallen_detected_rate",
        c.fallen_frames ? static_cast<double>(c.fallen_hit) / c.fallen_frames : 0.0, "%.4f");
  f.add("median_ms_per_frame", p.median_ms(), "%.3f");
  f.add("median_cpu_ms_per_frame", p.median_cpu_ms(), "%.3f");
  return f;
}

/// --image and --data: boxes, timing, and with --eval the figures. Returns the exit code.
int run_frames(const DetectArgs& a, Processor& process) {
  std::vector<Observation> obs;
  for (const auto& path : a.images) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    if (img.empty()) {
      std::fprintf(stderr, "twinsight detect: %s: cannot read image\n", path.c_str());
      return 1;
    }
    process(img, path, obs);
  }
  SequenceCounts counts;
  if (!a.data.empty()) counts = run_sequence(a, process);
  std::fprintf(stderr, "detect: %zu frames, median %.2f ms/frame wall, %.2f ms/frame thread CPU (one thread)\n",
               process.count(), process.median_ms(), process.median_cpu_ms());
  if (a.eval) {
    print_figures(a, sequence_figures(counts, process), process.boxes());
  } else if (a.json) {
    print_json({{"detections", process.boxes()}});
  }
  return 0;
}

int run_detect(DetectArgs& a, const detect::DetectorConfig& dc) {
  const std::optional<AnyDetector> det = make_detector(a, dc, a.data.empty());
  if (!det) return 1;
  Processor process(a, *det);
  if (a.eval_csv.empty()) return run_frames(a, process);
  const Runner run = [&](const cv::Mat& img, const std::string& name, std::vector<Observation>& o) {
    process(img, name, o);
  };
  // process.boxes() fills while the photos run; eval_photos prints it after the last one.
  const int rc = eval_photos(a, run, process.boxes());
  std::fprintf(stderr, "detect: %zu photos, median %.2f ms/photo wall, %.2f ms/photo thread CPU (one thread)\n",
               process.count(), process.median_ms(), process.median_cpu_ms());
  return rc;
}

}  // namespace

int cmd_detect(int argc, char** argv) {
  Command app{
      "Runs the cascade (or the HOG+SVM baseline) on images, a sequence or labelled photos;\n"
      "prints: frame x y w h score (one line per detection), then timing (median ms/frame).\n"
      "On photos (--image, --eval LABELS.csv) the smallest window defaults to the one of a\n"
      "24 px robot box (--min-h or the config's min_window_h_px set another).",
      "twinsight detect"};
  DetectArgs a;
  add_detect_options(app, a);
  auto check = [&] {
    a.eval = a.eval_option->count() > 0;
    return check_inputs(a);
  };
  if (const auto rc = app.read(argc, argv, check)) return *rc;
  detect::DetectorConfig dc;
  try {
    dc = detector_config(a);
  } catch (const std::exception& e) {
    return app.usage_error(e.what());
  }
  return app.run(1, [&] { return run_detect(a, dc); });
}

}  // namespace twinsight::tools
