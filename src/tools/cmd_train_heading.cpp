// twinsight train-heading: trains the heading SVM on sequence folders
// (docs/sequence_format.md) with a cross-validated grid search, and/or
// evaluates heading, foot and ground projection on held-out sequences from
// their ground-truth boxes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "twinsight/config/reader.hpp"
#include "twinsight/core/angle.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/detect/labels.hpp"
#include "twinsight/foot/foot.hpp"
#include "twinsight/geometry/camera.hpp"
#include "twinsight/heading/estimator.hpp"
#include "twinsight/heading/features.hpp"
#include "twinsight/heading/model.hpp"
#include "twinsight/heading/trainer.hpp"
#include "twinsight/tools/cli.hpp"
#include "twinsight/tools/figures.hpp"

namespace twinsight::tools {
namespace {

const char* kDescription =
    "Trains the heading SVM (libsvm C-SVC, RBF, probability outputs, 10 classes of\n"
    "36 deg) on ground-truth boxes of robots at least --min-visible visible and not\n"
    "fallen, choosing C and gamma by k-fold cross-validation over a grid on\n"
    "--threads threads. Writes MODEL_PREFIX.svm and MODEL_PREFIX.yaml.\n"
    "  twinsight train-heading --data SEQ_DIR... --out MODEL_PREFIX [options]\n"
    "  twinsight train-heading --model MODEL_PREFIX --eval SEQ_DIR... [options]\n"
    "(--csv LABELS.csv... adds the boxes of label files that carry a rel_heading_rad\n"
    "column, e.g. from `twinsight label-export`.)\n"
    "With --eval, measures on those (held-out) sequences: heading success (< 18 deg)\n"
    "and MAE, foot success (within 8 px) on boxes perturbed like a detector's,\n"
    "ground error relative to distance (1-5 m), and heading+foot time per box.";

struct Args {
  std::vector<std::string> data, eval, csv;
  std::string out, model;
  heading::TrainOptions train;
  int every = 1;
  int max_samples = 0;
  double min_visible = 0.5;
  double min_box_h = 24.0;
  bool mirror = false;
  double jitter = 0.0;
  double eval_jitter = 0.1;
  int window = 32;
  std::string layout = "paper";
  cv::Size body_grid{heading::FeatureLayout{}.body_cols, heading::FeatureLayout{}.body_rows};
  bool no_hue_hog = false;
  bool verbose = false;
  bool json = false;
  std::string foot_config;
  foot::FootConfig foot;  ///< From foot_config (defaults without).
  double foot_to_centre_m = geometry::CameraConfig{}.foot_to_centre_m;
};

/// `NAME A:B:STEP`: the grid A, A + STEP, ... up to B (STEP > 0, B >= A).
CLI::Option* add_grid_option(CLI::App& app, const std::string& name, std::vector<double>& grid,
                             const std::string& description) {
  auto set = [&grid, name](const std::string& s) {
    const std::vector<std::string> parts = CLI::detail::split(s, ':');
    double v[3] = {0, 0, 0};
    bool ok = parts.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) ok = CLI::detail::lexical_cast(parts[i], v[i]);
    if (!ok || v[2] <= 0 || v[1] < v[0]) {
      throw CLI::ValidationError(name, "bad grid '" + s + "', expected A:B:STEP (STEP > 0, B >= A)");
    }
    grid.clear();
    for (double x = v[0]; x <= v[1] + 1e-9; x += v[2]) grid.push_back(x);
  };
  return app.add_option_function<std::string>(name, set, description)->type_name("A:B:S");
}

void add_data_options(CLI::App& app, Args& a) {
  app.add_option("--data", a.data, "training sequences")->type_name("DIR...");
  app.add_option("--csv", a.csv, "training label files (image_path,x,y,w,h,label,rel_heading_rad)")
      ->type_name("FILE...");
  app.add_option("--eval", a.eval, "evaluation sequences")->type_name("DIR...");
  app.add_option("--out", a.out, "model to write (with --data)")->type_name("PREFIX");
  app.add_option("--model", a.model, "model to evaluate (default: the one just trained)")
      ->type_name("PREFIX");
  app.add_option("--every", a.every, "use every Nth frame")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  app.add_option("--min-visible", a.min_visible, "minimum visible fraction");
  app.add_option("--min-box-h", a.min_box_h, "minimum box height, px");
  app.add_option("--eval-jitter", a.eval_jitter, "box jitter for the evaluation, fraction");
  app.add_option("--foot-to-centre-m", a.foot_to_centre_m,
                 "ground correction from foot pixel to robot centre");
  app.add_option("--foot-config", a.foot_config,
                 "foot detector settings: the `foot:` section of FILE (defaults)")
      ->type_name("FILE");
  app.add_flag("--verbose", a.verbose, "print every foot miss");
  app.add_flag("--json", a.json, "print the evaluation's figures as one JSON object");
}

void add_training_options(CLI::App& app, Args& a) {
  heading::TrainOptions& t = a.train;
  app.add_option("--folds", t.folds, "cross-validation folds")
      ->check(CLI::Range(2, std::numeric_limits<int>::max()));
  app.add_option("--seed", t.seed, "seed of folds, augmentation, probability model");
  app.add_option("--threads", t.threads, "grid-search threads");
  add_grid_option(app, "--log2c", t.log2_c, "grid of log2 C")->default_str("1:9:2");
  add_grid_option(app, "--log2g", t.log2_gamma, "grid of log2 gamma")->default_str("-9:-1:2");
  app.add_option("--max-grid-samples", t.max_grid_samples, "grid search on at most N samples (0 = all)");
  app.add_option("--max-samples", a.max_samples,
                 "train (grid and final model) on at most N samples, drawn at random, at most "
                 "N/10 per class (0 = all); bounds the support vectors, hence model size and "
                 "time per box")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  app.add_flag("--mirror", a.mirror, "also train on mirrored crops (rho -> -rho)");
  app.add_option("--jitter", a.jitter, "training box jitter, fraction of box size");
  app.add_option("--window", a.window, "feature window, px");
  app.add_option("--layout", a.layout,
                 "paper (HOG of the upper box + box centre) or body_cells (also a colour-cell "
                 "map of the whole box)")
      ->check(CLI::IsMember({"paper", "body_cells"}));
  add_size_option(app, "--body-grid", a.body_grid, {1, 1}, "body_cells grid, columns x rows")
      ->type_name("CxR")
      ->default_str(std::to_string(a.body_grid.width) + "x" + std::to_string(a.body_grid.height));
  app.add_flag("--no-hue-hog", a.no_hue_hog, "body_cells without the hue HOG");
}

/// Empty when the flags name something to do, else what is missing.
std::string check_inputs(const Args& a) {
  const bool training = !a.data.empty() || !a.csv.empty();
  if (!training && a.eval.empty()) return "need --data, --csv or --eval";
  if (training && a.out.empty()) return "--data/--csv needs --out";
  if (!training && a.model.empty()) return "--eval needs --model or --data";
  return "";
}

bool usable(const dataset::RobotTruth& t, const Args& a) {
  return t.visible_fraction >= a.min_visible && !t.fallen && t.box.height >= a.min_box_h &&
         t.box.width >= 4.0F;
}

// Frame f's image when it shows a usable robot, else empty (also when the
// sequence holds no image of it: `sim --every N` writes some frames only).
cv::Mat usable_frame(const dataset::Sequence& seq, std::size_t f, const Args& a) {
  bool any = false;
  for (const auto& t : seq.truth[f]) any = any || usable(t, a);
  if (!any || !std::filesystem::exists(seq.frame_path(static_cast<int>(f)))) return {};
  return seq.load_frame(static_cast<int>(f));
}

cv::Rect2f jittered(const cv::Rect2f& b, double f, std::mt19937& rng) {
  if (f <= 0.0) return b;
  std::uniform_real_distribution<double> u(-f, f);
  const double x0 = b.x + u(rng) * b.width, x1 = b.x + b.width + u(rng) * b.width;
  const double y0 = b.y + u(rng) * b.height, y1 = b.y + b.height + u(rng) * b.height;
  return cv::Rect2f(static_cast<float>(x0), static_cast<float>(y0),
                    static_cast<float>(std::max(2.0, x1 - x0)), static_cast<float>(std::max(2.0, y1 - y0)));
}

/// The median; NaN for none (printed "nan").
double median(const std::vector<double>& v) { return v.empty() ? NAN : eval::median(v); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The labelled crops of the training data, as features; one seeded generator draws the
/// jitter, then the subsample.
class SampleCollector {
 public:
  SampleCollector(const Args& a, const heading::FeatureLayout& layout)
      : a_(a), fx_(layout), rng_(static_cast<std::uint32_t>(a.train.seed)) {}

  /// Every usable robot of the sequence; prints "DIR: N robot crops".
  void add_sequence(const std::string& dir) {
    const dataset::Sequence seq = dataset::load_sequence(dir);
    int used = 0;
    for (std::size_t f = 0; f < seq.frames.size(); f += static_cast<std::size_t>(a_.every)) {
      const cv::Mat img = usable_frame(seq, f, a_);
      if (img.empty()) continue;
      cv::Mat flipped;
      if (a_.mirror) cv::flip(img, flipped, 1);
      for (const auto& t : seq.truth[f]) {
        if (!usable(t, a_)) continue;
        if (add(img, flipped, t.box, t.rel_heading_rad)) ++used;
      }
    }
    std::printf("%s: %d robot crops\n", dir.c_str(), used);
    std::fflush(stdout);
  }

  /// Every box of a heading label file; an unreadable image is named on stderr.
  void add_csv(const std::string& csv) {
    int used = 0;
    const std::vector<detect::HeadingLabel> rows = detect::load_csv_heading_labels(csv);
    std::string loaded_path;
    cv::Mat img, flipped;
    for (const detect::HeadingLabel& l : rows) {
      if (l.box.height < a_.min_box_h || l.box.width < 4.0F) continue;
      if (l.image_path != loaded_path) {  // rows of one image are adjacent in exported files
        loaded_path = l.image_path;
        img = cv::imread(l.image_path, cv::IMREAD_COLOR);
        if (img.empty()) {
          std::fprintf(stderr, "train-heading: %s: cannot read image %s\n", csv.c_str(),
                       l.image_path.c_str());
        }
        if (!img.empty() && a_.mirror) cv::flip(img, flipped, 1);
      }
      if (img.empty()) continue;
      if (add(img, flipped, l.box, l.rel_heading_rad)) ++used;
    }
    std::printf("%s: %d robot crops\n", csv.c_str(), used);
    std::fflush(stdout);
  }

  /// --max-samples: a balanced random subsample, at most max_samples / classes per class,
  /// drawn with a seeded Fisher-Yates (std::shuffle's algorithm is unspecified).
  void subsample() {
    if (a_.max_samples <= 0 || static_cast<int>(labels_.size()) <= a_.max_samples) return;
    std::vector<std::vector<std::size_t>> by_class(heading::kNumClasses);
    for (std::size_t i = 0; i < labels_.size(); ++i) by_class[labels_[i]].push_back(i);
    const std::size_t cap =
        static_cast<std::size_t>(std::max(1, a_.max_samples / heading::kNumClasses));
    std::vector<std::size_t> keep;
    for (auto& members : by_class) {
      for (std::size_t i = members.size(); i > 1; --i) std::swap(members[i - 1], members[rng_() % i]);
      if (members.size() > cap) members.resize(cap);
      keep.insert(keep.end(), members.begin(), members.end());
    }
    std::sort(keep.begin(), keep.end());
    std::vector<std::vector<float>> kept_features;
    std::vector<int> kept_labels;
    for (const std::size_t i : keep) {
      kept_features.push_back(std::move(features_[i]));
      kept_labels.push_back(labels_[i]);
    }
    std::printf("max-samples %d: kept %zu of %zu samples\n", a_.max_samples, keep.size(),
                labels_.size());
    features_ = std::move(kept_features);
    labels_ = std::move(kept_labels);
  }

  [[nodiscard]] const std::vector<std::vector<float>>& features() const { return features_; }
  [[nodiscard]] const std::vector<int>& labels() const { return labels_; }

 private:
  // One labelled crop (box jittered) and, with --mirror, its mirror image (rho -> -rho).
  // Returns false when the crop is empty (nothing added).
  bool add(const cv::Mat& img, const cv::Mat& flipped, const cv::Rect2f& raw, double rel_heading_rad) {
    std::vector<float> x;
    const cv::Rect2f box = jittered(raw, a_.jitter, rng_);
    if (fx_.extract(img, box, x) == heading::CropStatus::kEmpty) return false;
    features_.push_back(x);
    labels_.push_back(heading::heading_class(rel_heading_rad));
    if (a_.mirror) {
      const cv::Rect2f m(static_cast<float>(img.cols) - box.x - box.width, box.y, box.width,
                         box.height);
      if (fx_.extract(flipped, m, x) != heading::CropStatus::kEmpty) {
        features_.push_back(x);
        labels_.push_back(heading::heading_class(-rel_heading_rad));
      }
    }
    return true;
  }

  const Args& a_;
  heading::FeatureExtractor fx_;
  std::mt19937 rng_;
  std::vector<std::vector<float>> features_;
  std::vector<int> labels_;
};

/// The grid search and the final model, written to --out.
void grid_search_and_save(const Args& a, const heading::FeatureLayout& layout,
                          const SampleCollector& samples, const std::string& from) {
  heading::TrainOptions opt = a.train;
  opt.trained_from = from;
  const auto t1 = std::chrono::steady_clock::now();
  heading::TrainReport report;
  const heading::HeadingModel model = heading::train_heading_model(
      samples.features(), samples.labels(), layout, opt, &report,
      [&](int done, int total, const heading::GridPoint& g) {
        std::printf("[%2d/%2d] log2C=%5.1f log2gamma=%5.1f cv_accuracy=%.4f  (%.0f s)\n", done,
                    total, g.log2_c, g.log2_gamma, g.cv_accuracy, seconds_since(t1));
        std::fflush(stdout);
      });
  const double secs = seconds_since(t1);
  std::printf("best: C=2^%.1f gamma=2^%.1f cv_accuracy=%.4f; grid search + final training %.1f s on %d threads\n",
              report.best.log2_c, report.best.log2_gamma, report.best.cv_accuracy, secs,
              opt.threads);
  model.save(a.out);
  std::printf("wrote %s.svm and %s.yaml\n", a.out.c_str(), a.out.c_str());
}

int train(const Args& a, const heading::FeatureLayout& layout) {
  SampleCollector samples(a, layout);
  std::string from;
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& dir : a.data) {
    from += (from.empty() ? "" : " ") + dir;
    samples.add_sequence(dir);
  }
  for (const std::string& csv : a.csv) {
    from += (from.empty() ? "" : " ") + csv;
    samples.add_csv(csv);
  }
  samples.subsample();
  std::vector<int> per_class(heading::kNumClasses, 0);
  for (const int l : samples.labels()) ++per_class[l];
  std::printf("samples: %zu (per class:", samples.labels().size());
  for (const int c : per_class) std::printf(" %d", c);
  std::printf("), features: %d, extraction %.1f s\n", layout.feature_length(), seconds_since(t0));
  if (samples.labels().empty()) {
    std::fprintf(stderr, "train-heading: no usable samples\n");
    return 1;
  }
  grid_search_and_save(a, layout, samples, from);
  return 0;
}

/// The evaluation's counts and samples over every usable robot box.
struct EvalStats {
  int n_head = 0, head_ok = 0, n_foot = 0, foot_ok = 0, bottom_ok = 0, foot_segmented = 0;
  int n_gt_foot = 0, gt_box_bottom_ok = 0, foot_v_ok = 0;
  double head_abs = 0.0, head_conf = 0.0, class_abs = 0.0;
  std::vector<double> radial_m, lateral_m, ground_rel_gtfoot, ground_rel_ourfoot, per_box_us,
      frame_us, heading_us;
};

/// One evaluation box: the heading of `obs.box` against the truth `t`, then foot and ground.
struct EvalFrame {
  const Args& a;
  const heading::HeadingEstimator& est;
  foot::FootDetector& feet;
  const geometry::CameraModel& cam;
  const std::string& dir;
  std::size_t f;
};

void score_heading(const EvalFrame& e, const cv::Mat& img, const dataset::RobotTruth& t,
                   Observation& obs, const std::vector<cv::Rect2f>& boxes, EvalStats& s) {
  const auto tb0 = std::chrono::steady_clock::now();
  heading::HeadingPrediction p;
  const heading::HeadingStatus hs = e.est.predict(img, obs.box, p);
  s.heading_us.push_back(
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tb0).count());
  e.feet.refine(img, obs, boxes);
  s.per_box_us.push_back(
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tb0).count());
  if (hs == heading::HeadingStatus::kOutsideImage) return;
  ++s.n_head;
  const double err = angle_distance(p.rel_heading_rad, t.rel_heading_rad);
  s.head_abs += err;
  s.head_conf += p.confidence;
  s.class_abs += angle_distance(heading::class_centre_rad(p.best_class), t.rel_heading_rad);
  if (err < deg_to_rad(18.0)) ++s.head_ok;
}

void score_foot_and_ground(const EvalFrame& e, const dataset::RobotTruth& t, Observation& obs,
                           EvalStats& s) {
  ++s.n_foot;
  if (std::abs(obs.foot_px.y - t.foot_px.y) <= 8.0) ++s.foot_v_ok;
  if (cv::norm(obs.foot_px - t.foot_px) <= 8.0) {
    ++s.foot_ok;
  } else if (e.a.verbose) {
    std::printf("foot miss: %s frame %zu robot %d box %.0f,%.0f,%.0fx%.0f gt (%.1f,%.1f) ours "
                "(%.1f,%.1f) status %d\n",
                e.dir.c_str(), e.f, t.robot_id, obs.box.x, obs.box.y, obs.box.width,
                obs.box.height, t.foot_px.x, t.foot_px.y, obs.foot_px.x, obs.foot_px.y,
                static_cast<int>(obs.foot_status));
  }
  const cv::Point2f bottom(obs.box.x + 0.5F * obs.box.width, obs.box.y + obs.box.height);
  if (cv::norm(bottom - t.foot_px) <= 8.0) ++s.bottom_ok;
  if (obs.foot_status == FootStatus::kSegmented) ++s.foot_segmented;
  ++s.n_gt_foot;
  const cv::Point2f gt_bottom(t.box.x + 0.5F * t.box.width, t.box.y + t.box.height);
  if (std::abs(gt_bottom.y - t.foot_px.y) <= 8.0) ++s.gt_box_bottom_ok;
  const double dist = std::hypot(t.ground_xy_m.x, t.ground_xy_m.y);
  if (dist < 1.0 || dist > 5.0) return;
  if (const auto g = e.cam.pixel_to_ground(t.foot_px)) {
    s.ground_rel_gtfoot.push_back(cv::norm(*g - t.ground_xy_m) / dist);
    const cv::Point2d ray = t.ground_xy_m / dist;
    const cv::Point2d err = t.ground_xy_m - *g;
    s.radial_m.push_back(err.dot(ray));
    s.lateral_m.push_back(err.x * -ray.y + err.y * ray.x);
  }
  if (e.cam.locate(obs, 0.0, e.a.foot_to_centre_m) == GroundStatus::kValid) {
    s.ground_rel_ourfoot.push_back(cv::norm(obs.ground_xy_m - t.ground_xy_m) / dist);
  }
}

void evaluate_sequence(const Args& a, const heading::HeadingEstimator& est, const std::string& dir,
                       std::mt19937& rng, EvalStats& s) {
  const dataset::Sequence seq = dataset::load_sequence(dir);
  const geometry::CameraCalibration calib = geometry::CameraCalibration::load(seq.camera_path());
  geometry::CameraModel cam(calib, {});
  foot::FootDetector feet(a.foot);
  for (std::size_t f = 0; f < seq.frames.size(); f += static_cast<std::size_t>(a.every)) {
    const cv::Mat img = usable_frame(seq, f, a);
    if (img.empty()) continue;
    const auto& fi = seq.frames[f];
    cam.set_pose({fi.cam_height_m, fi.cam_pitch_rad, fi.cam_roll_rad, 0.0});
    const auto tf0 = std::chrono::steady_clock::now();
    feet.observe_frame(img);
    s.frame_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tf0).count());
    // Detector-like boxes of every visible robot of the frame.
    std::vector<cv::Rect2f> boxes;
    for (const auto& t : seq.truth[f]) {
      boxes.push_back(t.visible_fraction > 0.0 ? jittered(t.box, a.eval_jitter, rng) : cv::Rect2f());
    }
    const EvalFrame e{a, est, feet, cam, dir, f};
    for (std::size_t ti = 0; ti < seq.truth[f].size(); ++ti) {
      const auto& t = seq.truth[f][ti];
      if (!usable(t, a)) continue;
      Observation obs;
      obs.box = boxes[ti];
      score_heading(e, img, t, obs, boxes, s);
      score_foot_and_ground(e, t, obs, s);
    }
  }
}

void print_evaluation(const Args& a, const EvalStats& s) {
  const int nh = std::max(1, s.n_head);
  std::printf("evaluation on %d robot boxes (eval jitter %.2f):\n", s.n_foot, a.eval_jitter);
  std::printf("  heading: success (<18 deg) %.1f %%, MAE %.1f deg (class centre only: %.1f deg), "
              "mean confidence %.2f, on %d boxes\n",
              100.0 * s.head_ok / nh, rad_to_deg(s.head_abs / nh), rad_to_deg(s.class_abs / nh),
              s.head_conf / nh, s.n_head);
  std::printf("  foot: within 8 px %.1f %% (|dv| <= 8 px: %.1f %%; segmented %.1f %%; jittered box bottom alone %.1f %%; "
              "exact gt box bottom row within 8 px %.1f %%)\n",
              100.0 * s.foot_ok / s.n_foot, 100.0 * s.foot_v_ok / s.n_foot,
              100.0 * s.foot_segmented / s.n_foot, 100.0 * s.bottom_ok / s.n_foot,
              100.0 * s.gt_box_bottom_ok / std::max(1, s.n_gt_foot));
  std::printf("  ground (1-5 m): median error / distance %.2f %% from the true foot pixel (%zu), "
              "%.2f %% from our foot pixel + %.2f m to the centre (%zu)\n",
              100.0 * median(s.ground_rel_gtfoot), s.ground_rel_gtfoot.size(),
              100.0 * median(s.ground_rel_ourfoot), a.foot_to_centre_m, s.ground_rel_ourfoot.size());
  std::printf("  ground from the true foot pixel: median radial offset (true - projected) %.3f m, "
              "median lateral %.3f m\n",
              median(s.radial_m), median(s.lateral_m));
  std::printf("  time: heading+foot median %.0f us per box (heading alone %.0f us); field-colour "
              "update median %.0f us per frame\n",
              median(s.per_box_us), median(s.heading_us), median(s.frame_us));
}

/// --json: the figures of print_evaluation(), fractions as percent like the text; a median
/// of nothing is null.
void print_evaluation_json(const Args& a, const EvalStats& s) {
  const int nh = std::max(1, s.n_head);
  auto med = [](const std::vector<double>& v) {
    return v.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(eval::median(v));
  };
  print_json({{"boxes", s.n_foot},
              {"eval_jitter", a.eval_jitter},
              {"heading_boxes", s.n_head},
              {"heading_success_pct", 100.0 * s.head_ok / nh},
              {"heading_mae_deg", rad_to_deg(s.head_abs / nh)},
              {"heading_class_centre_mae_deg", rad_to_deg(s.class_abs / nh)},
              {"heading_mean_confidence", s.head_conf / nh},
              {"foot_within_8px_pct", 100.0 * s.foot_ok / s.n_foot},
              {"foot_dv_within_8px_pct", 100.0 * s.foot_v_ok / s.n_foot},
              {"foot_segmented_pct", 100.0 * s.foot_segmented / s.n_foot},
              {"jittered_box_bottom_within_8px_pct", 100.0 * s.bottom_ok / s.n_foot},
              {"gt_box_bottom_within_8px_pct", 100.0 * s.gt_box_bottom_ok / std::max(1, s.n_gt_foot)},
              {"ground_rel_error_true_foot_median", med(s.ground_rel_gtfoot)},
              {"ground_rel_error_true_foot_count", s.ground_rel_gtfoot.size()},
              {"ground_rel_error_our_foot_median", med(s.ground_rel_ourfoot)},
              {"ground_rel_error_our_foot_count", s.ground_rel_ourfoot.size()},
              {"foot_to_centre_m", a.foot_to_centre_m},
              {"ground_radial_offset_median_m", med(s.radial_m)},
              {"ground_lateral_offset_median_m", med(s.lateral_m)},
              {"heading_foot_median_us_per_box", med(s.per_box_us)},
              {"heading_median_us_per_box", med(s.heading_us)},
              {"field_colour_median_us_per_frame", med(s.frame_us)}});
}

int evaluate(const Args& a, const std::string& model_path) {
  const heading::HeadingEstimator est = heading::HeadingEstimator::load(model_path);
  std::mt19937 rng(static_cast<std::uint32_t>(a.train.seed) + 1000U);
  EvalStats s;
  for (const std::string& dir : a.eval) evaluate_sequence(a, est, dir, rng, s);
  if (s.n_foot == 0) {
    std::fprintf(stderr, "train-heading: no usable robots in the evaluation sequences\n");
    return 1;
  }
  if (a.json) {
    print_evaluation_json(a, s);
  } else {
    print_evaluation(a, s);
  }
  return 0;
}

heading::FeatureLayout feature_layout(const Args& a) {
  heading::FeatureLayout layout;
  layout.window_px = a.window;
  heading::parse_layout_kind(a.layout, layout.kind);  // checked by --layout's IsMember
  layout.body_cols = a.body_grid.width;
  layout.body_rows = a.body_grid.height;
  layout.hue_hog = !a.no_hue_hog;
  layout.validate();
  return layout;
}

}  // namespace

int cmd_train_heading(int argc, char** argv) {
  Command app{kDescription, "twinsight train-heading"};
  Args a;
  add_data_options(app, a);
  add_training_options(app, a);
  if (const auto rc = app.read(argc, argv, [&] { return check_inputs(a); })) return *rc;
  return app.run(1, [&] {
    if (!a.foot_config.empty()) {
      a.foot = foot::parse_foot_config(config::Map::load_file(a.foot_config).map("foot"));
    }
    const heading::FeatureLayout layout = feature_layout(a);
    if (!a.data.empty() || !a.csv.empty()) {
      const int rc = train(a, layout);
      if (rc != 0) return rc;
    }
    if (!a.eval.empty()) return evaluate(a, a.model.empty() ? a.out : a.model);
    return 0;
  });
}

}  // namespace twinsight::tools
