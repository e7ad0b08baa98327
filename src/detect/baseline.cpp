#include "twinsight/detect/baseline.hpp"

#include <filesystem>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "twinsight/detect/scan_roi.hpp"

namespace twinsight::detect {

namespace {
cv::HOGDescriptor make_hog(int w, int h) {
  return cv::HOGDescriptor(cv::Size(w, h), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
}
}  // namespace

BaselineModel train_baseline(const CropSet& crops, int window_w_px, int window_h_px, float box_h_px,
                             double c) {
  BaselineModel m;
  m.window_w_px = window_w_px;
  m.window_h_px = window_h_px;
  m.box_h_px = box_h_px;
  m.box_aspect = crops.box_aspect;
  cv::HOGDescriptor hog = make_hog(window_w_px, window_h_px);
  cv::Mat samples;
  std::vector<int> labels;
  auto add = [&](const std::vector<cv::Mat>& v, int label) {
    for (const cv::Mat& crop : v) {
      std::vector<float> d;
      hog.compute(crop, d);
      samples.push_back(cv::Mat(d, true).reshape(1, 1));
      labels.push_back(label);
    }
  };
  add(crops.positives, 1);
  add(crops.negatives, -1);
  if (samples.empty()) return m;
  auto svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::LINEAR);
  svm->setC(c);
  svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 20000, 1e-6));
  svm->train(samples, cv::ml::ROW_SAMPLE, cv::Mat(labels, true));
  const cv::Mat sv = svm->getSupportVectors();  // linear: one compressed vector
  cv::Mat alpha;
  cv::Mat svidx;
  const double rho = svm->getDecisionFunction(0, alpha, svidx);
  // OpenCV's decision is sum(alpha sv . x) - rho, positive for the first class
  // label in sorted order (-1); flip so that robots score positive.
  m.svm_detector.resize(static_cast<std::size_t>(sv.cols) + 1);
  for (int i = 0; i < sv.cols; ++i) m.svm_detector[i] = -sv.at<float>(0, i);
  m.svm_detector[sv.cols] = static_cast<float>(rho);
  // Check the sign on the positives; flip if robots came out negative.
  BaselineDetector det(m, DetectorConfig{});
  double mean_pos = 0.0;
  for (const cv::Mat& p : crops.positives) mean_pos += det.score_crop(p);
  if (mean_pos < 0.0) {
    for (float& v : m.svm_detector) v = -v;
  }
  return m;
}

Status save_baseline(const BaselineModel& m, const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return Status::error(StatusCode::kIoError, path + ": cannot open for writing");
    fs << "format" << "twinsight-hog-svm-baseline" << "format_version" << kBaselineFormatVersion;
    fs << "window_w_px" << m.window_w_px << "window_h_px" << m.window_h_px;
    fs << "box_h_px" << m.box_h_px << "box_aspect" << m.box_aspect;
    fs << "svm_detector" << m.svm_detector;
    fs << "end" << "twinsight-baseline-end";
  } catch (const cv::Exception& e) {
    return Status::error(StatusCode::kIoError, path + ": " + e.what());
  }
  return Status::ok();
}

std::variant<BaselineModel, Status> load_baseline(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::error(StatusCode::kNotFound, path + ": baseline model file not found");
  }
  auto bad = [&](const std::string& w) { return Status::error(StatusCode::kInvalidInput, path + ": " + w); };
  BaselineModel m;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return bad("cannot parse baseline model");
    if (static_cast<std::string>(fs["format"]) != "twinsight-hog-svm-baseline") return bad("not a baseline model");
    if (static_cast<int>(fs["format_version"]) != kBaselineFormatVersion) return bad("format_version not supported");
    if (static_cast<std::string>(fs["end"]) != "twinsight-baseline-end") return bad("truncated model");
    m.window_w_px = static_cast<int>(fs["window_w_px"]);
    m.window_h_px = static_cast<int>(fs["window_h_px"]);
    m.box_h_px = static_cast<float>(fs["box_h_px"]);
    m.box_aspect = static_cast<float>(fs["box_aspect"]);
    fs["svm_detector"] >> m.svm_detector;
    const cv::HOGDescriptor hog = make_hog(m.window_w_px, m.window_h_px);
    if (m.svm_detector.size() != hog.getDescriptorSize() + 1) return bad("svm_detector size mismatch");
  } catch (const cv::Exception& e) {
    return bad(std::string("corrupt baseline model: ") + e.what());
  }
  return m;
}

BaselineDetector::BaselineDetector(const BaselineModel& model, DetectorConfig cfg)
    : model_(model), cfg_(std::move(cfg)), hog_(make_hog(model.window_w_px, model.window_h_px)) {
  if (model_.svm_detector.size() == hog_.getDescriptorSize() + 1) hog_.setSVMDetector(model_.svm_detector);
}

float BaselineDetector::score_crop(const cv::Mat& grey_window) const {
  std::vector<float> d;
  hog_.compute(grey_window, d);
  double s = model_.svm_detector.empty() ? 0.0 : model_.svm_detector.back();
  for (std::size_t i = 0; i < d.size() && i < model_.svm_detector.size(); ++i) s += d[i] * model_.svm_detector[i];
  return static_cast<float>(s);
}

void BaselineDetector::detect(const cv::Mat& bgr, std::vector<Observation>& out) const {
  out.clear();
  if (bgr.empty() || bgr.depth() != CV_8U || model_.svm_detector.empty()) return;
  const cv::Rect roi = scan_roi(cfg_, bgr.cols, bgr.rows);
  if (roi.width <= model_.window_w_px || roi.height <= model_.window_h_px) return;
  cv::Mat grey;
  if (bgr.channels() == 3) {
    cv::cvtColor(bgr(roi), grey, cv::COLOR_BGR2GRAY);
  } else if (bgr.channels() == 1) {
    grey = bgr(roi);
  } else {
    return;
  }
  const double f = model_.window_h_px / min_window_h_clamp().used_px;
  cv::Mat scaled;
  if (f < 1.0) {
    cv::resize(grey, scaled, cv::Size(), f, f, cv::INTER_AREA);
  } else {
    scaled = grey;
  }
  if (scaled.cols <= model_.window_w_px || scaled.rows <= model_.window_h_px) return;
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  const int stride = std::max(1, cfg_.stride_px);
  hog_.detectMultiScale(scaled, found, weights, 0.0, cv::Size(stride, stride), cv::Size(0, 0),
                        cfg_.scale_factor, 0.0, false);
  std::vector<RawHit> hits;
  CascadeModel geom;
  geom.window_w_px = model_.window_w_px;
  geom.window_h_px = model_.window_h_px;
  geom.box_h_px = model_.box_h_px;
  geom.box_aspect = model_.box_aspect;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const cv::Rect2f win(static_cast<float>(found[i].x / f + roi.x), static_cast<float>(found[i].y / f + roi.y),
                         static_cast<float>(found[i].width / f), static_cast<float>(found[i].height / f));
    if (win.height > cfg_.max_window_h_px) continue;
    hits.push_back({window_to_box(geom, win), static_cast<float>(i < weights.size() ? weights[i] : 0.0)});
  }
  out = group_hits(std::move(hits), cfg_.nms_iou, cfg_.min_neighbors, cfg_.min_score);
}

}  // namespace twinsight::detect
