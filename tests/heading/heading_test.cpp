#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "twinsight/core/angle.hpp"
#include "twinsight/heading/estimator.hpp"
#include "twinsight/heading/features.hpp"
#include "twinsight/heading/model.hpp"
#include "twinsight/heading/trainer.hpp"

namespace twinsight::heading {
namespace {

// A drawn "robot": grey body, round head with a red "face" dot whose position
// around the head encodes the heading class. Fixed seeds, so deterministic.
struct Drawn {
  cv::Mat bgr;
  cv::Rect2f box;
  int label = 0;
};

Drawn draw_robot(int label, std::mt19937& rng) {
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  Drawn d;
  d.label = label;
  d.bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 140, 50));
  cv::Mat noise(d.bgr.size(), CV_8UC3);
  cv::randn(noise, 0, 6);
  const double w = 60 + 6 * jitter(rng), h = 2 * w;
  const double x = 100 + 40 * jitter(rng), y = 40 + 20 * jitter(rng);
  d.box = cv::Rect2f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(w),
                     static_cast<float>(h));
  cv::rectangle(d.bgr, cv::Rect(int(x + 0.2 * w), int(y + 0.45 * h), int(0.6 * w), int(0.5 * h)),
                cv::Scalar(200, 200, 200), cv::FILLED);
  const cv::Point centre(int(x + w / 2), int(y + 0.25 * h));
  const int r = int(0.3 * w);
  cv::circle(d.bgr, centre, r, cv::Scalar(220, 220, 220), cv::FILLED);
  const double a = deg_to_rad(36.0 * label + 6.0 * jitter(rng));
  const cv::Point dot(int(centre.x + 0.75 * r * std::sin(a)), int(centre.y - 0.75 * r * std::cos(a)));
  cv::circle(d.bgr, dot, std::max(3, r / 3), cv::Scalar(30, 30, 230), cv::FILLED);
  d.bgr += noise;
  return d;
}

struct DataSet {
  std::vector<Drawn> drawn;
  std::vector<std::vector<float>> features;
  std::vector<int> labels;
};

DataSet make_set(int per_class, std::uint32_t seed, const FeatureExtractor& fx) {
  std::mt19937 rng(seed);
  DataSet s;
  for (int i = 0; i < per_class; ++i) {
    for (int k = 0; k < kNumClasses; ++k) {
      Drawn d = draw_robot(k, rng);
      std::vector<float> f;
      EXPECT_EQ(fx.extract(d.bgr, d.box, f), CropStatus::kOk);
      s.features.push_back(f);
      s.labels.push_back(k);
      s.drawn.push_back(std::move(d));
    }
  }
  return s;
}

TrainOptions small_grid() {
  TrainOptions o;
  o.folds = 3;
  o.seed = 5;
  o.threads = 2;
  o.log2_c = {1, 5};
  o.log2_gamma = {-7, -3};
  return o;
}

// Trained once for all tests (a second or two).
const HeadingModel& trained() {
  static const HeadingModel* m = [] {
    const FeatureExtractor fx{FeatureLayout{}};
    const DataSet train = make_set(30, 11, fx);
    return new HeadingModel(
        train_heading_model(train.features, train.labels, FeatureLayout{}, small_grid()));
  }();
  return *m;
}

std::string temp_prefix(const std::string& name) {
  return std::string(TWINSIGHT_BINARY_DIR) + "/heading_test_" + name;
}

TEST(Classes, CentresAndNearestClass) {
  EXPECT_NEAR(class_centre_rad(0), 0.0, 1e-12);
  EXPECT_NEAR(class_centre_rad(5), kPi, 1e-12);
  EXPECT_NEAR(class_centre_rad(6), deg_to_rad(-144), 1e-12);
  EXPECT_EQ(heading_class(deg_to_rad(17.9)), 0);
  EXPECT_EQ(heading_class(deg_to_rad(18.1)), 1);
  EXPECT_EQ(heading_class(deg_to_rad(-17.0)), 0);
  EXPECT_EQ(heading_class(deg_to_rad(-36.0)), 9);
  EXPECT_EQ(heading_class(kPi), 5);
  EXPECT_EQ(heading_class(-kPi + 1e-9), 5);
}

TEST(Features, LengthMatchesLayout) {
  const FeatureLayout l;
  EXPECT_EQ(l.hog_length(), 324);
  EXPECT_EQ(l.feature_length(), 650);
  const FeatureExtractor fx(l);
  std::mt19937 rng(1);
  const Drawn d = draw_robot(3, rng);
  std::vector<float> f;
  ASSERT_EQ(fx.extract(d.bgr, d.box, f), CropStatus::kOk);
  ASSERT_EQ(static_cast<int>(f.size()), 650);
  EXPECT_NEAR(f[648], (d.box.x + d.box.width / 2) / 320.0, 1e-6);
  EXPECT_NEAR(f[649], (d.box.y + d.box.height / 2) / 240.0, 1e-6);
  FeatureLayout bad;
  bad.block_stride_px = 5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Features, ClippedAndOutsideBoxesAreFlagged) {
  const FeatureExtractor fx{FeatureLayout{}};
  const cv::Mat img(240, 320, CV_8UC3, cv::Scalar(0, 128, 0));
  std::vector<float> f;
  double inside = 0.0;
  EXPECT_EQ(fx.extract(img, {-30, -10, 60, 120}, f, &inside), CropStatus::kClipped);
  EXPECT_EQ(f.size(), 650U);
  EXPECT_NEAR(inside, (30.0 * 50.0) / (60.0 * 60.0), 1e-6);
  EXPECT_EQ(fx.extract(img, {290, 200, 60, 120}, f), CropStatus::kClipped);
  EXPECT_EQ(fx.extract(img, {400, 10, 60, 120}, f), CropStatus::kEmpty);
  EXPECT_EQ(fx.extract(img, {10, 10, 0, 120}, f), CropStatus::kEmpty);
  EXPECT_EQ(fx.extract(cv::Mat(), {10, 10, 60, 120}, f), CropStatus::kEmpty);
  EXPECT_EQ(fx.extract(img, {NAN, 10, 60, 120}, f), CropStatus::kEmpty);
}

TEST(Scaling, FitMapsRangeToUnitInterval) {
  const std::vector<std::vector<float>> s = {{1, 5, 2}, {3, 5, -2}, {2, 5, 0}};
  const FeatureScaling sc = FeatureScaling::fit(s);
  std::vector<float> x = {1, 5, 2};
  sc.apply(x);
  EXPECT_FLOAT_EQ(x[0], 0.0F);
  EXPECT_FLOAT_EQ(x[1], 0.0F);  // Constant feature.
  EXPECT_FLOAT_EQ(x[2], 1.0F);
  x = {2, 7, -2};
  sc.apply(x);
  EXPECT_FLOAT_EQ(x[0], 0.5F);
  EXPECT_FLOAT_EQ(x[2], 0.0F);
  x = {5, 5, 0};  // Outside the training range: linear, not clamped.
  sc.apply(x);
  EXPECT_FLOAT_EQ(x[0], 2.0F);
}

TEST(Scaling, StoredInModelAndApplied) {
  const HeadingModel& m = trained();
  ASSERT_EQ(m.scaling().size(), 650U);
  const std::string prefix = temp_prefix("scale");
  m.save(prefix);
  const HeadingModel back = HeadingModel::load(prefix);
  ASSERT_EQ(back.scaling().size(), 650U);
  for (std::size_t i = 0; i < 650; ++i) {
    ASSERT_FLOAT_EQ(back.scaling().min[i], m.scaling().min[i]);
    ASSERT_FLOAT_EQ(back.scaling().max[i], m.scaling().max[i]);
  }
  // predict() takes raw features and applies the stored scaling itself: its
  // answer agrees with the SVM's decision on the manually scaled features.
  const FeatureExtractor fx{FeatureLayout{}};
  const DataSet test = make_set(4, 99, fx);
  int agree = 0;
  for (std::size_t i = 0; i < test.features.size(); ++i) {
    HeadingPrediction p;
    ASSERT_TRUE(back.predict(test.features[i], p));
    std::vector<float> scaled = test.features[i];
    back.scaling().apply(scaled);
    if (back.predict_class_scaled(scaled) == p.best_class) ++agree;
  }
  EXPECT_GE(agree, static_cast<int>(0.9 * test.features.size()));
  // A raw vector of the wrong length is refused, not read past its end.
  HeadingPrediction p;
  EXPECT_FALSE(back.predict(std::vector<float>(649, 0.0F), p));
}

TEST(Training, SyntheticOrientationIsLearnt) {
  const HeadingModel& m = trained();
  EXPECT_GT(m.metadata().cv_accuracy, 0.8);
  const FeatureExtractor fx{FeatureLayout{}};
  const DataSet test = make_set(10, 12345, fx);
  int correct = 0, within18 = 0;
  double abs_err = 0.0;
  for (std::size_t i = 0; i < test.features.size(); ++i) {
    HeadingPrediction p;
    ASSERT_TRUE(m.predict(test.features[i], p));
    if (p.best_class == test.labels[i]) ++correct;
    const double err = angle_distance(p.rel_heading_rad, class_centre_rad(test.labels[i]));
    abs_err += err;
    if (err < deg_to_rad(18)) ++within18;
    double sum = 0;
    for (const double q : p.probability) sum += q;
    EXPECT_NEAR(sum, 1.0, 1e-6);
    EXPECT_GE(p.confidence, 0.0);
    EXPECT_LE(p.confidence, 1.0);
  }
  const double n = static_cast<double>(test.features.size());
  EXPECT_GE(correct / n, 0.85);
  EXPECT_GE(within18 / n, 0.85);
  EXPECT_LE(rad_to_deg(abs_err / n), 12.0);
}

TEST(Training, DeterministicForAnyThreadCount) {
  const FeatureExtractor fx{FeatureLayout{}};
  const DataSet train = make_set(8, 3, fx);
  TrainOptions o = small_grid();
  TrainReport r1, r2;
  o.threads = 1;
  (void)train_heading_model(train.features, train.labels, FeatureLayout{}, o, &r1);
  o.threads = 2;
  int calls = 0;
  (void)train_heading_model(train.features, train.labels, FeatureLayout{}, o, &r2,
                            [&](int done, int total, const GridPoint&) {
                              ++calls;
                              EXPECT_LE(done, total);
                            });
  EXPECT_EQ(calls, 4);
  ASSERT_EQ(r1.grid.size(), r2.grid.size());
  for (std::size_t i = 0; i < r1.grid.size(); ++i) {
    EXPECT_EQ(r1.grid[i].cv_accuracy, r2.grid[i].cv_accuracy);
  }
  EXPECT_EQ(r1.best.log2_c, r2.best.log2_c);
  EXPECT_EQ(r1.best.log2_gamma, r2.best.log2_gamma);
}

TEST(Training, RejectsWrongFeatureLength) {
  std::vector<std::vector<float>> f = {std::vector<float>(10, 0.0F)};
  EXPECT_THROW(train_heading_model(f, {0}, FeatureLayout{}, small_grid()), std::invalid_argument);
}

TEST(Model, SaveLoadRoundTripGivesSamePredictions) {
  const HeadingModel& m = trained();
  const std::string prefix = temp_prefix("rt");
  m.save(prefix);
  const HeadingModel back = HeadingModel::load(prefix + ".yaml");
  EXPECT_EQ(back.metadata().samples, m.metadata().samples);
  EXPECT_DOUBLE_EQ(back.metadata().c, m.metadata().c);
  const FeatureExtractor fx{FeatureLayout{}};
  const DataSet test = make_set(3, 7, fx);
  for (const auto& f : test.features) {
    HeadingPrediction a, b;
    ASSERT_TRUE(m.predict(f, a));
    ASSERT_TRUE(back.predict(f, b));
    EXPECT_EQ(a.best_class, b.best_class);
    EXPECT_NEAR(angle_distance(a.rel_heading_rad, b.rel_heading_rad), 0.0, 1e-4);
    for (int k = 0; k < kNumClasses; ++k) EXPECT_NEAR(a.probability[k], b.probability[k], 1e-5);
  }
}

std::string read_text(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect_load_error(const std::string& path, const std::string& fragment) {
  try {
    (void)HeadingModel::load(path);
    FAIL() << "expected HeadingModelError";
  } catch (const HeadingModelError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Model, BadFilesGiveClearErrors) {
  const std::string prefix = temp_prefix("bad");
  trained().save(prefix);
  const std::string yaml = read_text(prefix + ".yaml");
  const std::string svm = read_text(prefix + ".svm");

  expect_load_error(temp_prefix("missing"), "heading_test_missing.yaml: heading model file missing");

  // Layout for another window size: feature length no longer matches.
  std::string y2 = yaml;
  y2.replace(y2.find("window_px: 32"), 13, "window_px: 48");
  std::ofstream(prefix + "_w.yaml") << y2;
  std::ofstream(prefix + "_w.svm") << svm;
  expect_load_error(prefix + "_w", "feature_length 650 does not match the layout (1802)");

  // Layout and feature_length consistent with 48 px, but scaling/SVM of 650.
  std::string y3 = y2;
  y3.replace(y3.find("feature_length: 650"), 19, "feature_length: 1802");
  std::ofstream(prefix + "_s.yaml") << y3;
  std::ofstream(prefix + "_s.svm") << svm;
  expect_load_error(prefix + "_s", "scaling has 650 features, layout needs 1802");

  std::ofstream(prefix + "_c.yaml") << yaml;
  std::ofstream(prefix + "_c.svm") << "this is not a libsvm model\n";
  expect_load_error(prefix + "_c", "_c.svm: not a valid libsvm model");

  std::ofstream(prefix + "_v.yaml") << std::string(yaml).replace(yaml.find("format_version: 2"), 17,
                                                                 "format_version: 9");
  std::ofstream(prefix + "_v.svm") << svm;
  expect_load_error(prefix + "_v", "format_version 9, this build reads 1..2");

  std::ofstream(prefix + "_id.yaml") << std::string(yaml).replace(yaml.find("id: paper"), 9,
                                                                  "id: torso");
  std::ofstream(prefix + "_id.svm") << svm;
  expect_load_error(prefix + "_id", "layout: unknown id 'torso'");

  std::ofstream(prefix + "_g.yaml") << "%YAML:1.0\n---\n: [ {\n";
  std::ofstream(prefix + "_g.svm") << svm;
  expect_load_error(prefix + "_g", "_g.yaml");
}

TEST(Model, VersionOneFileLoadsAsThePaperLayout) {
  // Models written before layout ids (format_version 1, e.g. an older shipped
  // model) have no 'id' and are the paper's layout.
  const std::string prefix = temp_prefix("v1");
  trained().save(prefix);
  std::string yaml = read_text(prefix + ".yaml");
  yaml.replace(yaml.find("format_version: 2"), 17, "format_version: 1");
  yaml.erase(yaml.find("id: paper"), std::string("id: paper").size());
  std::ofstream(prefix + "_1.yaml") << yaml;
  std::ofstream(prefix + "_1.svm") << read_text(prefix + ".svm");
  const HeadingModel back = HeadingModel::load(prefix + "_1");
  EXPECT_EQ(back.layout().kind, LayoutKind::kPaper);
  EXPECT_EQ(back.layout().feature_length(), 650);
}

TEST(Features, BodyCellsLayoutAddsColourCells) {
  FeatureLayout l;
  l.kind = LayoutKind::kBodyCells;
  l.body_cols = 4;
  l.body_rows = 8;
  EXPECT_EQ(l.cell_length(), 96);
  EXPECT_EQ(l.feature_length(), 650 + 96);
  const FeatureExtractor fx(l);
  std::mt19937 rng(1);
  const Drawn d = draw_robot(0, rng);  // Face dot at the top of the head.
  std::vector<float> f;
  ASSERT_EQ(fx.extract(d.bgr, d.box, f), CropStatus::kOk);
  ASSERT_EQ(static_cast<int>(f.size()), 650 + 96);
  // The red dot (saturated, not green) shows as accent in the top rows only;
  // the grey body and the green field have none.
  double accent_top = 0.0, accent_bottom = 0.0;
  for (int cy = 0; cy < 8; ++cy) {
    for (int cx = 0; cx < 4; ++cx) {
      const float a = f[648 + 3 * (cy * 4 + cx) + 1];
      EXPECT_GE(a, 0.0F);
      EXPECT_LE(a, 1.0F);
      (cy < 2 ? accent_top : accent_bottom) += a;
    }
  }
  EXPECT_GT(accent_top, 0.2);
  EXPECT_EQ(accent_bottom, 0.0);
  // The box centre stays last.
  EXPECT_NEAR(f[650 + 96 - 2], (d.box.x + d.box.width / 2) / 320.0, 1e-6);
  FeatureLayout no_hue = l;
  no_hue.hue_hog = false;
  EXPECT_EQ(no_hue.feature_length(), 324 + 96 + 2);
  std::vector<float> g;
  ASSERT_EQ(FeatureExtractor(no_hue).extract(d.bgr, d.box, g), CropStatus::kOk);
  ASSERT_EQ(static_cast<int>(g.size()), 324 + 96 + 2);
  for (int i = 0; i < 324; ++i) EXPECT_EQ(g[i], f[i]) << i;          // Same grey HOG,
  for (int i = 0; i < 96; ++i) EXPECT_EQ(g[324 + i], f[648 + i]) << i;  // same cells.
  FeatureLayout bad = l;
  bad.body_rows = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Model, BodyCellsModelRoundTrip) {
  FeatureLayout l;
  l.kind = LayoutKind::kBodyCells;
  l.window_px = 24;
  l.body_cols = 4;
  l.body_rows = 8;
  l.hue_hog = false;
  const FeatureExtractor fx(l);
  const DataSet train = make_set(12, 21, fx);
  TrainOptions o = small_grid();
  o.log2_c = {3};
  o.log2_gamma = {-5};
  const HeadingModel m = train_heading_model(train.features, train.labels, l, o);
  const std::string prefix = temp_prefix("cells");
  m.save(prefix);
  EXPECT_NE(read_text(prefix + ".yaml").find("id: body_cells"), std::string::npos);
  const HeadingModel back = HeadingModel::load(prefix);
  EXPECT_EQ(back.layout().kind, LayoutKind::kBodyCells);
  EXPECT_EQ(back.layout().body_cols, 4);
  EXPECT_EQ(back.layout().body_rows, 8);
  EXPECT_EQ(back.layout().window_px, 24);
  EXPECT_FALSE(back.layout().hue_hog);
  const DataSet test = make_set(2, 8, fx);
  for (const auto& f : test.features) {
    HeadingPrediction a, b;
    ASSERT_TRUE(m.predict(f, a));
    ASSERT_TRUE(back.predict(f, b));
    EXPECT_EQ(a.best_class, b.best_class);
    for (int k = 0; k < kNumClasses; ++k) EXPECT_NEAR(a.probability[k], b.probability[k], 1e-5);
  }
  // A paper-layout feature vector does not fit this model.
  const FeatureExtractor paper{FeatureLayout{}};
  std::vector<float> x;
  ASSERT_EQ(paper.extract(test.drawn[0].bgr, test.drawn[0].box, x), CropStatus::kOk);
  HeadingPrediction p;
  EXPECT_FALSE(back.predict(x, p));
}

TEST(Estimator, FillsObservationAndFlagsClippedBoxes) {
  const std::string prefix = temp_prefix("est");
  trained().save(prefix);
  const HeadingEstimator est = HeadingEstimator::load(prefix);
  std::mt19937 rng(77);
  const Drawn d = draw_robot(5, rng);
  Observation obs;
  obs.box = d.box;
  EXPECT_EQ(est.estimate(d.bgr, obs), HeadingStatus::kOk);
  EXPECT_TRUE(obs.has_heading);
  EXPECT_LT(angle_distance(obs.rel_heading_rad, kPi), deg_to_rad(18));
  EXPECT_GT(obs.heading_confidence, 0.3);

  Observation clipped;
  clipped.box = cv::Rect2f(-40, -20, 80, 160);
  EXPECT_EQ(est.estimate(d.bgr, clipped), HeadingStatus::kClipped);
  EXPECT_TRUE(clipped.has_heading);
  EXPECT_LE(clipped.heading_confidence, 1.0);

  Observation outside;
  outside.box = cv::Rect2f(1000, 1000, 80, 160);
  outside.has_heading = true;
  EXPECT_EQ(est.estimate(d.bgr, outside), HeadingStatus::kOutsideImage);
  EXPECT_FALSE(outside.has_heading);
  EXPECT_EQ(outside.heading_confidence, 0.0);
  EXPECT_EQ(est.estimate(cv::Mat(), obs), HeadingStatus::kOutsideImage);
}

}  // namespace
}  // namespace twinsight::heading
