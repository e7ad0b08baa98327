// Trainer stage targets, model round trip, bad model files, detection on
// held-out procedurally generated scenes, bad input images.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "twinsight/detect/baseline.hpp"
#include "twinsight/detect/cascade.hpp"
#include "twinsight/detect/detector.hpp"
#include "twinsight/detect/synth.hpp"
#include "twinsight/detect/trainer.hpp"

namespace twinsight::detect {
namespace {

// `n` 320 x 240 scenes; robots `min_h_px`..`max_h_px` high (default: the training sizes).
std::vector<LabeledImage> synth_set(std::uint64_t first_seed, int n, int robots = 2, int fallen = 1,
                                    int min_h_px = 60, int max_h_px = 110) {
  std::vector<LabeledImage> v;
  SynthOptions o;
  o.size = {320, 240};
  o.robots = robots;
  o.fallen = fallen;
  o.min_h_px = min_h_px;
  o.max_h_px = max_h_px;
  for (int i = 0; i < n; ++i) v.push_back(make_synth_scene(first_seed + i, o));
  return v;
}

TrainerConfig small_config(WeakKind learner) {
  TrainerConfig c;
  c.stages = 3;
  c.positives = 150;
  c.negatives = 300;
  c.learner = learner;
  c.candidates_per_round = 24;
  c.min_negative_window_h_px = 64;
  c.max_negative_window_h_px = 200;
  c.seed = 5;
  return c;
}

class TrainedCascade : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = new TrainResult(train_cascade(synth_set(1000, 60), small_config(WeakKind::kLinear)));
  }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }
  static std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("twinsight_det_" + std::to_string(::getpid()) + "_" + name))
        .string();
  }
  static TrainResult* result_;
};
TrainResult* TrainedCascade::result_ = nullptr;

TEST_F(TrainedCascade, EveryStageMeetsItsTargetsOnTheTrainingSet) {
  const TrainerConfig cfg = small_config(WeakKind::kLinear);
  ASSERT_EQ(result_->reports.size(), 3U) << result_->stop_reason;
  for (const StageReport& r : result_->reports) {
    EXPECT_GE(r.hit_rate, cfg.min_hit_rate) << "stage " << r.stage;
    EXPECT_LE(r.fp_rate, cfg.max_fp_rate) << "stage " << r.stage;
    EXPECT_GE(r.positives, cfg.positives / 2);
    EXPECT_EQ(r.negatives, cfg.negatives);
    EXPECT_GE(r.weak, 1);
  }
  // Hard negatives: later stages see windows the earlier ones passed.
  EXPECT_LT(result_->reports.back().acceptance, 0.5);
  EXPECT_EQ(result_->model.metadata.at("seed"), "5");
}

// Robots found at IoU >= 0.5 (one detection each) in `scenes` by `det`; `total` robots,
// `false_pos` detections that found none.
int robots_found(const Detector& det, const std::vector<LabeledImage>& scenes, int& total,
                 int& false_pos) {
  int found = 0;
  total = 0;
  false_pos = 0;
  for (const LabeledImage& li : scenes) {
    std::vector<Observation> obs;
    det.detect(li.bgr, obs);
    std::vector<char> matched(obs.size(), 0);
    for (const LabeledBox& b : li.robots) {
      if (b.label != BoxLabel::kRobot) continue;
      ++total;
      for (std::size_t i = 0; i < obs.size(); ++i) {
        if (!matched[i] && box_iou(obs[i].box, b.box) >= 0.5F) {
          matched[i] = 1;
          ++found;
          break;
        }
      }
    }
    for (char m : matched) false_pos += m ? 0 : 1;
  }
  return found;
}

TEST_F(TrainedCascade, DetectsRobotsInHeldOutScenes) {
  DetectorConfig dc;
  dc.min_window_h_px = 64;
  dc.max_window_h_px = 200;
  // The coarse screen runs 1 of the 3 stages (the shipped models: 3 of 20); screening
  // with all 3 would make it the whole cascade on a coarse grid.
  dc.refine_stages = 1;
  const Detector det(result_->model, dc);
  int total = 0;
  int false_pos = 0;
  const int found = robots_found(det, synth_set(90000, 10), total, false_pos);
  EXPECT_GE(found, total * 7 / 10) << found << " of " << total;
  EXPECT_LE(false_pos, total) << false_pos << " false positives";
}

// `a` and `b` evaluate as many windows and accept the same ones, with the same margins.
void expect_same_raw_hits(const Detector& a, const Detector& b, const std::vector<LabeledImage>& scenes) {
  for (const LabeledImage& li : scenes) {
    std::vector<RawHit> ha;
    std::vector<RawHit> hb;
    a.detect_raw(li.bgr, ha);
    b.detect_raw(li.bgr, hb);
    EXPECT_EQ(a.last_window_count(), b.last_window_count());
    ASSERT_EQ(ha.size(), hb.size());
    for (std::size_t i = 0; i < ha.size(); ++i) {
      EXPECT_EQ(ha[i].margin, hb[i].margin);
      EXPECT_EQ(ha[i].box, hb[i].box);
    }
  }
}

// Windows from min_h_px to 200 px, with or without the upscaled octave.
DetectorConfig scan_from(double min_h_px, UpscaleOctave up) {
  DetectorConfig dc;
  dc.min_window_h_px = min_h_px;
  dc.max_window_h_px = 200;
  dc.upscale_octave = up;
  return dc;
}

TEST_F(TrainedCascade, UpscaledOctaveFindsRobotsBelowTheSmallestWindow) {
  // Robots of 22..28 px: under the model's smallest box (0.8 x 64 px window -> 41.6 px box
  // for a 52 px box in the window), so without the 2x octave no window fits them at IoU 0.5.
  const std::vector<LabeledImage> scenes = synth_set(95000, 12, 3, 0, 22, 28);
  DetectorConfig dc = scan_from(26.0, UpscaleOctave::kOff);
  dc.refine_stages = 1;
  const Detector off(result_->model, dc);
  EXPECT_TRUE(off.min_window_h_clamp().raised());
  int total = 0;
  int false_pos = 0;
  EXPECT_EQ(robots_found(off, scenes, total, false_pos), 0);
  dc.upscale_octave = UpscaleOctave::kOn;
  const Detector on(result_->model, dc);
  EXPECT_FALSE(on.min_window_h_clamp().raised());
  const int found = robots_found(on, scenes, total, false_pos);
  EXPECT_GE(found, total * 6 / 10) << found << " of " << total;
}

TEST_F(TrainedCascade, UpscaledOctaveChangesNothingAboveTheSmallestWindow) {
  // The daemon's min_window_h_px (104) is above 0.8 x 64: the 2x octave is never scanned.
  DetectorConfig dc = scan_from(52.0, UpscaleOctave::kOff);
  dc.min_neighbors = 1;
  const Detector off(result_->model, dc);
  dc.upscale_octave = UpscaleOctave::kOn;
  const Detector on(result_->model, dc);
  expect_same_raw_hits(off, on, synth_set(7100, 3));
}

TEST_F(TrainedCascade, SaveLoadRoundTripGivesIdenticalScores) {
  const std::string path = temp_path("model.yml");
  ASSERT_TRUE(save_cascade(result_->model, path).is_ok());
  auto loaded = load_cascade(path);
  ASSERT_TRUE(std::holds_alternative<CascadeModel>(loaded)) << std::get<Status>(loaded).message;
  const CascadeModel& m2 = std::get<CascadeModel>(loaded);
  ASSERT_EQ(m2.stages.size(), result_->model.stages.size());
  ASSERT_EQ(m2.blocks, result_->model.blocks);
  EXPECT_EQ(m2.metadata, result_->model.metadata);
  DetectorConfig dc;
  dc.min_window_h_px = 64;
  dc.max_window_h_px = 200;
  dc.min_neighbors = 1;
  const Detector a(result_->model, dc);
  const Detector b(m2, dc);
  expect_same_raw_hits(a, b, synth_set(7000, 3));
  std::filesystem::remove(path);
}

TEST_F(TrainedCascade, BadModelFilesGiveClearErrors) {
  const std::string good = temp_path("good.yml");
  ASSERT_TRUE(save_cascade(result_->model, good).is_ok());
  std::stringstream ss;
  ss << std::ifstream(good).rdbuf();
  const std::string text = ss.str();
  auto write = [&](const std::string& name, const std::string& content) {
    const std::string p = temp_path(name);
    std::ofstream(p) << content;
    return p;
  };
  auto error_of = [](const std::string& p) {
    auto r = load_cascade(p);
    return std::holds_alternative<Status>(r) ? std::get<Status>(r).message : std::string();
  };
  const std::string missing = error_of(temp_path("does_not_exist.yml"));
  EXPECT_NE(missing.find("not found"), std::string::npos) << missing;
  for (double frac : {0.1, 0.5, 0.9, 0.99}) {
    const std::string p = write("trunc.yml", text.substr(0, static_cast<std::size_t>(text.size() * frac)));
    const std::string e = error_of(p);
    EXPECT_FALSE(e.empty()) << "truncated at " << frac;
    EXPECT_NE(e.find(p), std::string::npos) << e;
  }
  std::string v2 = text;
  v2.replace(v2.find("format_version: 1"), 17, "format_version: 2");
  const std::string ev = error_of(write("v2.yml", v2));
  EXPECT_NE(ev.find("format_version 2 not supported"), std::string::npos) << ev;
  const std::string eg = error_of(write("garbage.yml", "%YAML:1.0\n---\n\x01\x02 {[}: ::\n"));
  EXPECT_FALSE(eg.empty());
  const std::string eo = error_of(write("other.yml", "%YAML:1.0\n---\nfoo: 1\n"));
  EXPECT_NE(eo.find("not a twinsight HOG cascade"), std::string::npos) << eo;
  std::string bad_block = text;
  const auto pos = bad_block.find("block:");
  ASSERT_NE(pos, std::string::npos);
  bad_block.replace(pos, 6, "block:9999");
  EXPECT_FALSE(error_of(write("badblock.yml", bad_block)).empty());
  for (const char* n : {"good.yml", "trunc.yml", "v2.yml", "garbage.yml", "other.yml", "badblock.yml"}) {
    std::filesystem::remove(temp_path(n));
  }
  // The detector factory forwards the error.
  DetectorConfig dc;
  dc.model_path = temp_path("does_not_exist.yml");
  auto d = Detector::create(dc);
  ASSERT_TRUE(std::holds_alternative<Status>(d));
  EXPECT_EQ(std::get<Status>(d).code, StatusCode::kNotFound);
}

TEST_F(TrainedCascade, EmptyTinyAndOddImagesGiveNoDetections) {
  const Detector det(result_->model, DetectorConfig{});
  std::vector<Observation> out(3);
  det.detect(cv::Mat(), out);
  EXPECT_TRUE(out.empty());
  for (const cv::Size s : {cv::Size(1, 1), cv::Size(31, 63), cv::Size(32, 64), cv::Size(33, 1000),
                           cv::Size(1000, 20)}) {
    out.assign(2, Observation{});
    det.detect(cv::Mat(s, CV_8UC3, cv::Scalar(40, 140, 40)), out);
    EXPECT_TRUE(out.empty()) << s;
  }
  det.detect(cv::Mat(100, 100, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5)), out);  // wrong depth
  EXPECT_TRUE(out.empty());
  det.detect(cv::Mat(101, 77, CV_8UC1, cv::Scalar(90)), out);  // flat grey, odd size
  EXPECT_TRUE(out.empty());
}

TEST_F(TrainedCascade, RoiLimitsTheScannedRows) {
  DetectorConfig dc;
  dc.min_window_h_px = 64;
  dc.max_window_h_px = 200;
  const Detector full(result_->model, dc);
  dc.roi_v_min_px = 120;
  const Detector lower(result_->model, dc);
  const LabeledImage li = synth_set(123, 1)[0];
  std::vector<Observation> out;
  full.detect(li.bgr, out);
  lower.detect(li.bgr, out);
  EXPECT_LT(lower.last_window_count(), full.last_window_count());
  for (const Observation& o : out) EXPECT_GE(o.box.y + o.box.height, 120.0F);
}

TEST_F(TrainedCascade, CoarseToFineKeepsTheDetectionsWithFewerWindows) {
  DetectorConfig full;
  full.min_window_h_px = 64;
  full.max_window_h_px = 200;
  full.stride_px = 2;
  full.coarse_stride_px = 0;
  full.min_neighbors = 3;  // the grouping this comparison was written with (default now 2)
  DetectorConfig coarse = full;
  coarse.coarse_stride_px = 8;
  coarse.refine_stages = 1;
  const Detector a(result_->model, full);
  const Detector b(result_->model, coarse);
  int kept = 0;
  int total = 0;
  long long windows_a = 0;
  long long windows_b = 0;
  for (const LabeledImage& li : synth_set(91000, 6)) {
    std::vector<Observation> oa;
    std::vector<Observation> ob;
    a.detect(li.bgr, oa);
    windows_a += a.last_window_count();
    b.detect(li.bgr, ob);
    windows_b += b.last_window_count();
    for (const Observation& o : oa) {
      ++total;
      bool hit = false;
      for (const Observation& p : ob) hit = hit || box_iou(o.box, p.box) >= 0.5F;
      kept += hit ? 1 : 0;
    }
  }
  ASSERT_GT(total, 0);
  EXPECT_GE(kept * 10, total * 9) << kept << " of " << total;
  EXPECT_LT(windows_b * 2, windows_a) << windows_b << " vs " << windows_a;
}

TEST_F(TrainedCascade, EarlyRejectionBoundKeepsEveryDecision) {
  const CascadeModel& m = result_->model;
  IntegralHog hog;
  const LabeledImage li = synth_set(92000, 1)[0];
  cv::Mat grey;
  cv::cvtColor(li.bgr, grey, cv::COLOR_BGR2GRAY);
  hog.compute(grey);
  ScaledModel with = scale_model(m, 1.3, hog.row_stride());
  ScaledModel without = with;
  without.rest_max.clear();
  int passed_any = 0;
  for (int y = 0; y + 90 <= grey.rows; y += 3) {
    for (int x = 0; x + 45 <= grey.cols; x += 3) {
      float sa = 0.0F;
      float sb = 0.0F;
      const int pa = eval_cascade(m, with, hog.at(x, y), -1, sa);
      const int pb = eval_cascade(m, without, hog.at(x, y), -1, sb);
      ASSERT_EQ(pa, pb) << x << "," << y;
      if (pa == static_cast<int>(m.stages.size())) {
        EXPECT_EQ(sa, sb);
      } else {
        EXPECT_LT(sa, 0.0F);
        EXPECT_GE(sa, sb - 1e-5F);  // an upper bound of the rejected stage's margin
      }
      passed_any += pa > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(passed_any, 0);
}

TEST(StumpCascade, StumpLearnerAlsoMeetsStageTargets) {
  TrainerConfig cfg = small_config(WeakKind::kStump);
  cfg.stages = 2;
  const TrainResult r = train_cascade(synth_set(1000, 40), cfg);
  ASSERT_EQ(r.reports.size(), 2U) << r.stop_reason;
  for (const StageReport& s : r.reports) {
    EXPECT_GE(s.hit_rate, cfg.min_hit_rate);
    EXPECT_LE(s.fp_rate, cfg.max_fp_rate);
  }
  for (const Stage& st : r.model.stages) {
    for (const WeakLearner& w : st.weak) EXPECT_EQ(w.kind, WeakKind::kStump);
  }
}

TEST(FpRateThreshold, CarriedNegativesAndRelaxedThresholdsKeepTheTargets) {
  TrainerConfig cfg = small_config(WeakKind::kLinear);
  const std::vector<LabeledImage> data = synth_set(1000, 40);
  const TrainResult hit = train_cascade(data, cfg);
  cfg.stage_threshold = StageThreshold::kFpRate;
  cfg.negative_reuse = NegativeReuse::kCarry;
  const TrainResult fp = train_cascade(data, cfg);
  ASSERT_EQ(fp.reports.size(), 3U) << fp.stop_reason;
  ASSERT_EQ(hit.reports.size(), 3U) << hit.stop_reason;
  // Stage 1 sees the same positives and negatives either way: only the threshold differs.
  EXPECT_EQ(fp.reports[0].weak, hit.reports[0].weak);
  EXPECT_GE(fp.reports[0].hit_rate, hit.reports[0].hit_rate);
  EXPECT_GE(fp.reports[0].fp_rate, hit.reports[0].fp_rate);
  EXPECT_LE(fp.model.stages[0].threshold, hit.model.stages[0].threshold);
  for (const StageReport& s : fp.reports) {
    EXPECT_GE(s.hit_rate, cfg.min_hit_rate) << "stage " << s.stage;
    EXPECT_LE(s.fp_rate, cfg.max_fp_rate) << "stage " << s.stage;
    EXPECT_EQ(s.negatives, cfg.negatives) << "stage " << s.stage;
  }
  EXPECT_EQ(fp.reports[0].carried_negatives, 0);
  // What stage k accepted of its negatives (fp_rate of them) starts stage k + 1.
  for (std::size_t k = 1; k < fp.reports.size(); ++k) {
    const auto expected = static_cast<int>(std::lround(fp.reports[k - 1].fp_rate * cfg.negatives));
    EXPECT_EQ(fp.reports[k].carried_negatives, expected) << "stage " << k;
    EXPECT_GT(fp.reports[k].carried_negatives, 0);
  }
  EXPECT_EQ(fp.model.metadata.at("stage_threshold"), "fp");
  EXPECT_EQ(fp.model.metadata.at("negative_reuse"), "carry");
}

TEST(Determinism, SameSeedAndThreadsGiveTheSameCascade) {
  TrainerConfig cfg = small_config(WeakKind::kLinear);
  cfg.stages = 2;
  cfg.threads = 2;
  const std::vector<LabeledImage> data = synth_set(1000, 30);
  const TrainResult a = train_cascade(data, cfg);
  const TrainResult b = train_cascade(data, cfg);
  ASSERT_EQ(a.model.stages.size(), 2U) << a.stop_reason;
  ASSERT_EQ(b.model.stages.size(), a.model.stages.size());
  for (std::size_t s = 0; s < a.model.stages.size(); ++s) {
    const Stage& x = a.model.stages[s];
    const Stage& y = b.model.stages[s];
    EXPECT_EQ(x.threshold, y.threshold) << "stage " << s;
    ASSERT_EQ(x.weak.size(), y.weak.size()) << "stage " << s;
    for (std::size_t i = 0; i < x.weak.size(); ++i) {
      EXPECT_EQ(x.weak[i].threshold, y.weak[i].threshold);
      EXPECT_EQ(x.weak[i].weights, y.weak[i].weights);
    }
    EXPECT_EQ(a.reports[s].scanned_windows, b.reports[s].scanned_windows);
  }
  EXPECT_EQ(a.model.blocks, b.model.blocks);
}

TEST(TimeBudget, SpentBudgetStopsBeforeTheNextStage) {
  TrainerConfig cfg = small_config(WeakKind::kLinear);
  cfg.max_train_seconds = 1e-9;  // spent while the positives are cropped
  const TrainResult r = train_cascade(synth_set(1000, 10), cfg);
  EXPECT_TRUE(r.reports.empty());
  EXPECT_NE(r.stop_reason.find("time budget"), std::string::npos) << r.stop_reason;
}

TEST(Baseline, TrainsAndSeparatesItsCrops) {
  TrainerConfig cfg = small_config(WeakKind::kLinear);
  const CropSet crops = make_crops(synth_set(1000, 30), cfg);
  ASSERT_EQ(crops.positives.size(), 150U);
  ASSERT_EQ(crops.negatives.size(), 300U);
  const BaselineModel m = train_baseline(crops, 32, 64, 52.0F);
  const BaselineDetector det(m, DetectorConfig{});
  int correct = 0;
  for (const auto& p : crops.positives) correct += det.score_crop(p) > 0.0F ? 1 : 0;
  for (const auto& n : crops.negatives) correct += det.score_crop(n) < 0.0F ? 1 : 0;
  EXPECT_GT(correct, 0.9 * 450);
  const std::string path = (std::filesystem::temp_directory_path() / "twinsight_det_baseline.yml").string();
  ASSERT_TRUE(save_baseline(m, path).is_ok());
  auto loaded = load_baseline(path);
  ASSERT_TRUE(std::holds_alternative<BaselineModel>(loaded)) << std::get<Status>(loaded).message;
  EXPECT_EQ(std::get<BaselineModel>(loaded).svm_detector, m.svm_detector);
  std::vector<Observation> out(1);
  det.detect(cv::Mat(), out);
  EXPECT_TRUE(out.empty());
  std::filesystem::remove(path);
}

TEST(DetectorConfigTest, ParsesAndValidates) {
  const auto m = config::Map::load_string(
      "model_path: x.yml\nmin_window_h_px: 80\nmax_window_h_px: 400\nscale_factor: 1.3\n"
      "stride_px: 3\nroi_v_min_px: 100\nnms_iou: 0.4\nmin_neighbors: 3\n"
      "coarse_stride_px: 0\nrefine_stages: 2\n",
      "det.yaml");
  const DetectorConfig c = parse_detector_config(m);
  EXPECT_EQ(c.model_path, "x.yml");
  EXPECT_EQ(c.min_window_h_px, 80.0);
  EXPECT_EQ(c.stride_px, 3);
  EXPECT_EQ(c.min_neighbors, 3);
  EXPECT_EQ(c.coarse_stride_px, 0);
  EXPECT_EQ(c.refine_stages, 2);
  EXPECT_THROW(parse_detector_config(config::Map::load_string("refine_stages: 0\n", "d.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_detector_config(config::Map::load_string("scale_factor: 0.5\n", "d.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_detector_config(config::Map::load_string("bogus: 1\n", "d.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_detector_config(config::Map::load_string("roi_px: [1, 2]\n", "d.yaml")),
               config::ConfigError);
}

TEST(GroupHitsTest, OneBoxPerClusterAndMinNeighbors) {
  std::vector<RawHit> hits = {{{10, 10, 20, 40}, 1.0F}, {{12, 11, 20, 40}, 0.5F},
                              {{11, 9, 21, 41}, 0.2F},  {{200, 10, 20, 40}, 3.0F}};
  auto out = group_hits(hits, 0.3, 2, 0.0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_NEAR(out[0].box.x, 11.0F, 1e-4);
  EXPECT_GT(out[0].score, 3.0F);
  out = group_hits(hits, 0.3, 1, 0.0);
  EXPECT_EQ(out.size(), 2U);
}

}  // namespace
}  // namespace twinsight::detect
