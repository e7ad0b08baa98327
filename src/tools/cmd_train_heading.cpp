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
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "twinsight/config/reader.hpp"
#include "twinsight/core/angle.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/detect/labels.hpp"
#include "twinsight/foot/foot.hpp"
#include "twinsight/geometry/camera.hpp"
#include "twinsight/heading/estimator.hpp"
#include "twinsight/heading/features.hpp"
#include "twinsight/heading/model.hpp"
#include "twinsight/heading/trainer.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

const char* kUsage =
    "usage: twinsight train-heading --data SEQ_DIR... --out MODEL_PREFIX [options]\n"
    "       twinsight train-heading --model MODEL_PREFIX --eval SEQ_DIR... [options]\n"
    "       (--csv LABELS.csv... adds the boxes of label files that carry a\n"
    "       rel_heading_rad column, e.g. from `twinsight label-export`)\n"
    "\n"
    "Trains the heading SVM (libsvm C-SVC, RBF, probability outputs, 10 classes of\n"
    "36 deg) on ground-truth boxes of robots at least --min-visible visible and not\n"
    "fallen, choosing C and gamma by k-fold cross-validation over a grid on\n"
    "--threads threads. Writes MODEL_PREFIX.svm and MODEL_PREFIX.yaml.\n"
    "With --eval, measures on those (held-out) sequences: heading success (< 18 deg)\n"
    "and MAE, foot success (within 8 px) on boxes perturbed like a detector's,\n"
    "ground error relative to distance (1-5 m), and heading+foot time per box.\n"
    "\n"
    "options:\n"
    "  --data DIR...          training sequences\n"
    "  --csv FILE...          training label files (image_path,x,y,w,h,label,rel_heading_rad)\n"
    "  --eval DIR...          evaluation sequences\n"
    "  --out PREFIX           model to write (with --data)\n"
    "  --model PREFIX         model to evaluate (default: the one just trained)\n"
    "  --folds N              cross-validation folds (5)\n"
    "  --seed N               seed of folds, augmentation, probability model (1)\n"
    "  --threads N            grid-search threads (2)\n"
    "  --log2c A:B:S          grid of log2 C (1:9:2)\n"
    "  --log2g A:B:S          grid of log2 gamma (-9:-1:2)\n"
    "  --max-grid-samples N   grid search on at most N samples (0 = all)\n"
    "  --max-samples N        train (grid and final model) on at most N samples, drawn\n"
    "                         at random, at most N/10 per class (0 = all); bounds the\n"
    "                         support vectors, hence model size and time per box\n"
    "  --every N              use every Nth frame (1)\n"
    "  --min-visible F        minimum visible fraction (0.5)\n"
    "  --min-box-h PX         minimum box height (24)\n"
    "  --mirror               also train on mirrored crops (rho -> -rho)\n"
    "  --jitter F             training box jitter, fraction of box size (0)\n"
    "  --eval-jitter F        box jitter for the evaluation, fraction (0.1)\n"
    "  --window PX            feature window (32)\n"
    "  --layout ID            paper (default: HOG of the upper box + box centre) or\n"
    "                         body_cells (also a colour-cell map of the whole box)\n"
    "  --body-grid CxR        body_cells grid, columns x rows (6x12)\n"
    "  --no-hue-hog           body_cells without the hue HOG\n"
    "  --foot-to-centre-m M   ground correction from foot pixel to robot centre (0.12)\n"
    "  --foot-config FILE     foot detector settings: the `foot:` section of FILE (defaults)\n"
    "  --verbose              print every foot miss\n";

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
  heading::LayoutKind layout = heading::LayoutKind::kPaper;
  int body_cols = heading::FeatureLayout{}.body_cols;
  int body_rows = heading::FeatureLayout{}.body_rows;
  bool hue_hog = true;
  bool verbose = false;
  foot::FootConfig foot;
  double foot_to_centre_m = geometry::CameraConfig{}.foot_to_centre_m;
};

std::vector<double> parse_range(const std::string& s) {
  double a = 0, b = 0, step = 1;
  if (std::sscanf(s.c_str(), "%lf:%lf:%lf", &a, &b, &step) != 3 || step <= 0 || b < a) {
    throw std::invalid_argument("bad grid '" + s + "', expected A:B:STEP");
  }
  std::vector<double> v;
  for (double x = a; x <= b + 1e-9; x += step) v.push_back(x);
  return v;
}

Args parse_args(int argc, char** argv) {
  Args a;
  std::vector<std::string>* list = nullptr;
  ArgReader args(argc, argv);
  while (args.next()) {
    const std::string& s = args.arg();
    if (s.rfind("--", 0) != 0) {
      if (list == nullptr) throw ArgError("unexpected argument '" + s + "'");
      list->push_back(s);
      continue;
    }
    list = nullptr;
    if (s == "--data") {
      list = &a.data;
    } else if (s == "--csv") {
      list = &a.csv;
    } else if (s == "--eval") {
      list = &a.eval;
    } else if (s == "--out") {
      a.out = args.value();
    } else if (s == "--model") {
      a.model = args.value();
    } else if (s == "--folds") {
      a.train.folds = args.integer<int>(2);
    } else if (s == "--seed") {
      a.train.seed = args.integer<int>();
    } else if (s == "--threads") {
      a.train.threads = args.integer<int>();
    } else if (s == "--log2c") {
      a.train.log2_c = parse_range(args.value());
    } else if (s == "--log2g") {
      a.train.log2_gamma = parse_range(args.value());
    } else if (s == "--max-grid-samples") {
      a.train.max_grid_samples = args.integer<int>();
    } else if (s == "--max-samples") {
      a.max_samples = std::max(0, args.integer<int>());
    } else if (s == "--every") {
      a.every = std::max(1, args.integer<int>());
    } else if (s == "--min-visible") {
      a.min_visible = args.real();
    } else if (s == "--min-box-h") {
      a.min_box_h = args.real();
    } else if (s == "--mirror") {
      a.mirror = true;
    } else if (s == "--jitter") {
      a.jitter = args.real();
    } else if (s == "--eval-jitter") {
      a.eval_jitter = args.real();
    } else if (s == "--foot-to-centre-m") {
      a.foot_to_centre_m = args.real();
    } else if (s == "--foot-config") {
      a.foot = foot::parse_foot_config(config::Map::load_file(args.value()).map("foot"));
    } else if (s == "--verbose") {
      a.verbose = true;
    } else if (s == "--window") {
      a.window = args.integer<int>();
    } else if (s == "--layout") {
      const std::string id = args.value();
      if (!heading::parse_layout_kind(id, a.layout)) args.bad_value(id, "paper or body_cells");
    } else if (s == "--no-hue-hog") {
      a.hue_hog = false;
    } else if (s == "--body-grid") {
      const std::string g = args.value();
      if (std::sscanf(g.c_str(), "%dx%d", &a.body_cols, &a.body_rows) != 2) {
        args.bad_value(g, "COLSxROWS");
      }
    } else {
      args.unknown();
    }
  }
  const bool training = !a.data.empty() || !a.csv.empty();
  if (!training && a.eval.empty()) throw std::invalid_argument("need --data, --csv or --eval");
  if (training && a.out.empty()) throw std::invalid_argument("--data/--csv needs --out");
  if (!training && a.model.empty()) throw std::invalid_argument("--eval needs --model or --data");
  return a;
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

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

int train(const Args& a, const heading::FeatureLayout& layout) {
  const heading::FeatureExtractor fx(layout);
  std::vector<std::vector<float>> features;
  std::vector<int> labels;
  std::mt19937 rng(static_cast<std::uint32_t>(a.train.seed));
  std::string from;
  const auto t0 = std::chrono::steady_clock::now();
  // One labelled crop (box jittered) and, with --mirror, its mirror image (rho -> -rho).
  // Returns false when the crop is empty (nothing added).
  const auto add_sample = [&](const cv::Mat& img, const cv::Mat& flipped, const cv::Rect2f& raw,
                              double rel_heading_rad) {
    std::vector<float> x;
    const cv::Rect2f box = jittered(raw, a.jitter, rng);
    if (fx.extract(img, box, x) == heading::CropStatus::kEmpty) return false;
    features.push_back(x);
    labels.push_back(heading::heading_class(rel_heading_rad));
    if (a.mirror) {
      const cv::Rect2f m(static_cast<float>(img.cols) - box.x - box.width, box.y, box.width,
                         box.height);
      if (fx.extract(flipped, m, x) != heading::CropStatus::kEmpty) {
        features.push_back(x);
        labels.push_back(heading::heading_class(-rel_heading_rad));
      }
    }
    return true;
  };
  for (const std::string& dir : a.data) {
    const dataset::Sequence seq = dataset::load_sequence(dir);
    from += (from.empty() ? "" : " ") + dir;
    int used = 0;
    for (std::size_t f = 0; f < seq.frames.size(); f += static_cast<std::size_t>(a.every)) {
      const cv::Mat img = usable_frame(seq, f, a);
      if (img.empty()) continue;
      cv::Mat flipped;
      if (a.mirror) cv::flip(img, flipped, 1);
      for (const auto& t : seq.truth[f]) {
        if (!usable(t, a)) continue;
        if (add_sample(img, flipped, t.box, t.rel_heading_rad)) ++used;
      }
    }
    std::printf("%s: %d robot crops\n", dir.c_str(), used);
    std::fflush(stdout);
  }
  for (const std::string& csv : a.csv) {
    from += (from.empty() ? "" : " ") + csv;
    int used = 0;
    const std::vector<detect::HeadingLabel> rows = detect::load_csv_heading_labels(csv);
    std::string loaded_path;
    cv::Mat img, flipped;
    for (const detect::HeadingLabel& l : rows) {
      if (l.box.height < a.min_box_h || l.box.width < 4.0F) continue;
      if (l.image_path != loaded_path) {  // rows of one image are adjacent in exported files
        loaded_path = l.image_path;
        img = cv::imread(l.image_path, cv::IMREAD_COLOR);
        if (img.empty()) {
          std::fprintf(stderr, "train-heading: %s: cannot read image %s\n", csv.c_str(),
                       l.image_path.c_str());
        }
        if (!img.empty() && a.mirror) cv::flip(img, flipped, 1);
      }
      if (img.empty()) continue;
      if (add_sample(img, flipped, l.box, l.rel_heading_rad)) ++used;
    }
    std::printf("%s: %d robot crops\n", csv.c_str(), used);
    std::fflush(stdout);
  }
  if (a.max_samples > 0 && static_cast<int>(labels.size()) > a.max_samples) {
    // Balanced random subsample: at most max_samples / classes per class,
    // drawn with a seeded Fisher-Yates (std::shuffle's algorithm is unspecified).
    std::vector<std::vector<std::size_t>> by_class(heading::kNumClasses);
    for (std::size_t i = 0; i < labels.size(); ++i) by_class[labels[i]].push_back(i);
    const std::size_t cap =
        static_cast<std::size_t>(std::max(1, a.max_samples / heading::kNumClasses));
    std::vector<std::size_t> keep;
    for (auto& members : by_class) {
      for (std::size_t i = members.size(); i > 1; --i) {
        std::swap(members[i - 1], members[rng() % i]);
      }
      if (members.size() > cap) members.resize(cap);
      keep.insert(keep.end(), members.begin(), members.end());
    }
    std::sort(keep.begin(), keep.end());
    std::vector<std::vector<float>> kept_features;
    std::vector<int> kept_labels;
    for (const std::size_t i : keep) {
      kept_features.push_back(std::move(features[i]));
      kept_labels.push_back(labels[i]);
    }
    std::printf("max-samples %d: kept %zu of %zu samples\n", a.max_samples, keep.size(),
                labels.size());
    features = std::move(kept_features);
    labels = std::move(kept_labels);
  }
  std::vector<int> per_class(heading::kNumClasses, 0);
  for (const int l : labels) ++per_class[l];
  std::printf("samples: %zu (per class:", labels.size());
  for (const int c : per_class) std::printf(" %d", c);
  std::printf("), features: %d, extraction %.1f s\n", layout.feature_length(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (labels.empty()) {
    std::fprintf(stderr, "train-heading: no usable samples\n");
    return 1;
  }
  heading::TrainOptions opt = a.train;
  opt.trained_from = from;
  const auto t1 = std::chrono::steady_clock::now();
  heading::TrainReport report;
  const heading::HeadingModel model = heading::train_heading_model(
      features, labels, layout, opt, &report,
      [&](int done, int total, const heading::GridPoint& g) {
        std::printf("[%2d/%2d] log2C=%5.1f log2gamma=%5.1f cv_accuracy=%.4f  (%.0f s)\n", done,
                    total, g.log2_c, g.log2_gamma, g.cv_accuracy,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
        std::fflush(stdout);
      });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("best: C=2^%.1f gamma=2^%.1f cv_accuracy=%.4f; grid search + final training %.1f s on %d threads\n",
              report.best.log2_c, report.best.log2_gamma, report.best.cv_accuracy, secs,
              opt.threads);
  model.save(a.out);
  std::printf("wrote %s.svm and %s.yaml\n", a.out.c_str(), a.out.c_str());
  return 0;
}

int evaluate(const Args& a, const std::string& model_path) {
  const heading::HeadingEstimator est = heading::HeadingEstimator::load(model_path);
  std::mt19937 rng(static_cast<std::uint32_t>(a.train.seed) + 1000U);
  int n_head = 0, head_ok = 0, n_foot = 0, foot_ok = 0, bottom_ok = 0, foot_segmented = 0;
  int n_gt_foot = 0, gt_box_bottom_ok = 0, foot_v_ok = 0;
  double head_abs = 0.0, head_conf = 0.0, class_abs = 0.0;
  std::vector<double> radial_m, lateral_m, ground_rel_gtfoot, ground_rel_ourfoot, per_box_us, frame_us;
  std::vector<double> heading_us;
  for (const std::string& dir : a.eval) {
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
      frame_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tf0).count());
      // Detector-like boxes of every visible robot of the frame.
      std::vector<cv::Rect2f> boxes;
      for (const auto& t : seq.truth[f]) {
        boxes.push_back(t.visible_fraction > 0.0 ? jittered(t.box, a.eval_jitter, rng) : cv::Rect2f());
      }
      for (std::size_t ti = 0; ti < seq.truth[f].size(); ++ti) {
        const auto& t = seq.truth[f][ti];
        if (!usable(t, a)) continue;
        Observation obs;
        obs.box = boxes[ti];
        const auto tb0 = std::chrono::steady_clock::now();
        heading::HeadingPrediction p;
        const heading::HeadingStatus hs = est.predict(img, obs.box, p);
        heading_us.push_back(
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tb0).count());
        feet.refine(img, obs, boxes);
        per_box_us.push_back(
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tb0).count());
        if (hs != heading::HeadingStatus::kOutsideImage) {
          ++n_head;
          const double err = angle_distance(p.rel_heading_rad, t.rel_heading_rad);
          head_abs += err;
          head_conf += p.confidence;
          class_abs += angle_distance(heading::class_centre_rad(p.best_class), t.rel_heading_rad);
          if (err < deg_to_rad(18.0)) ++head_ok;
        }
        ++n_foot;
        if (std::abs(obs.foot_px.y - t.foot_px.y) <= 8.0) ++foot_v_ok;
        if (cv::norm(obs.foot_px - t.foot_px) <= 8.0) {
          ++foot_ok;
        } else if (a.verbose) {
          std::printf("foot miss: %s frame %zu robot %d box %.0f,%.0f,%.0fx%.0f gt (%.1f,%.1f) ours "
                      "(%.1f,%.1f) status %d\n",
                      dir.c_str(), f, t.robot_id, obs.box.x, obs.box.y, obs.box.width,
                      obs.box.height, t.foot_px.x, t.foot_px.y, obs.foot_px.x, obs.foot_px.y,
                      static_cast<int>(obs.foot_status));
        }
        const cv::Point2f bottom(obs.box.x + 0.5F * obs.box.width, obs.box.y + obs.box.height);
        if (cv::norm(bottom - t.foot_px) <= 8.0) ++bottom_ok;
        if (obs.foot_status == FootStatus::kSegmented) ++foot_segmented;
        ++n_gt_foot;
        const cv::Point2f gt_bottom(t.box.x + 0.5F * t.box.width, t.box.y + t.box.height);
        if (std::abs(gt_bottom.y - t.foot_px.y) <= 8.0) ++gt_box_bottom_ok;
        const double dist = std::hypot(t.ground_xy_m.x, t.ground_xy_m.y);
        if (dist >= 1.0 && dist <= 5.0) {
          if (const auto g = cam.pixel_to_ground(t.foot_px)) {
            ground_rel_gtfoot.push_back(cv::norm(*g - t.ground_xy_m) / dist);
            const cv::Point2d ray = t.ground_xy_m / dist;
            const cv::Point2d e = t.ground_xy_m - *g;
            radial_m.push_back(e.dot(ray));
            lateral_m.push_back(e.x * -ray.y + e.y * ray.x);
          }
          if (cam.locate(obs, 0.0, a.foot_to_centre_m) == GroundStatus::kValid) {
            ground_rel_ourfoot.push_back(cv::norm(obs.ground_xy_m - t.ground_xy_m) / dist);
          }
        }
      }
    }
  }
  if (n_foot == 0) {
    std::fprintf(stderr, "train-heading: no usable robots in the evaluation sequences\n");
    return 1;
  }
  std::printf("evaluation on %d robot boxes (eval jitter %.2f):\n", n_foot, a.eval_jitter);
  std::printf("  heading: success (<18 deg) %.1f %%, MAE %.1f deg (class centre only: %.1f deg), "
              "mean confidence %.2f, on %d boxes\n",
              100.0 * head_ok / std::max(1, n_head), rad_to_deg(head_abs / std::max(1, n_head)),
              rad_to_deg(class_abs / std::max(1, n_head)), head_conf / std::max(1, n_head), n_head);
  std::printf("  foot: within 8 px %.1f %% (|dv| <= 8 px: %.1f %%; segmented %.1f %%; jittered box bottom alone %.1f %%; "
              "exact gt box bottom row within 8 px %.1f %%)\n",
              100.0 * foot_ok / n_foot, 100.0 * foot_v_ok / n_foot, 100.0 * foot_segmented / n_foot, 100.0 * bottom_ok / n_foot,
              100.0 * gt_box_bottom_ok / std::max(1, n_gt_foot));
  std::printf("  ground (1-5 m): median error / distance %.2f %% from the true foot pixel (%zu), "
              "%.2f %% from our foot pixel + %.2f m to the centre (%zu)\n",
              100.0 * median(ground_rel_gtfoot), ground_rel_gtfoot.size(),
              100.0 * median(ground_rel_ourfoot), a.foot_to_centre_m, ground_rel_ourfoot.size());
  std::printf("  ground from the true foot pixel: median radial offset (true - projected) %.3f m, "
              "median lateral %.3f m\n",
              median(radial_m), median(lateral_m));
  std::printf("  time: heading+foot median %.0f us per box (heading alone %.0f us); field-colour "
              "update median %.0f us per frame\n",
              median(per_box_us), median(heading_us), median(frame_us));
  return 0;
}

}  // namespace

int cmd_train_heading(int argc, char** argv) {
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  try {
    const Args a = parse_args(argc, argv);
    heading::FeatureLayout layout;
    layout.window_px = a.window;
    layout.kind = a.layout;
    layout.body_cols = a.body_cols;
    layout.body_rows = a.body_rows;
    layout.hue_hog = a.hue_hog;
    layout.validate();
    if (!a.data.empty() || !a.csv.empty()) {
      const int rc = train(a, layout);
      if (rc != 0) return rc;
    }
    if (!a.eval.empty()) return evaluate(a, a.model.empty() ? a.out : a.model);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "train-heading: %s\n", e.what());
    return 1;
  }
}

}  // namespace twinsight::tools
