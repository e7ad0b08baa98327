// Baseline for `twinsight bench`: OpenCV's cv::HOGDescriptor (dense HOG,
// 8 px cells, 16 px blocks) with a linear SVM (cv::ml::SVM) trained on the
// same crops as the cascade, behind the same interface as Detector.
// Thread-compatible; a BaselineDetector is owned by one thread.
#pragma once
#include <string>
#include <variant>
#include <vector>

#include <opencv2/objdetect.hpp>

#include "twinsight/core/observation.hpp"
#include "twinsight/core/status.hpp"
#include "twinsight/detect/detector.hpp"
#include "twinsight/detect/trainer.hpp"

namespace twinsight::detect {

constexpr int kBaselineFormatVersion = 1;

struct BaselineModel {
  int window_w_px = 32;
  int window_h_px = 64;
  float box_h_px = 52.0F;
  float box_aspect = 0.45F;
  std::vector<float> svm_detector;  ///< HOGDescriptor::setSVMDetector layout: w..., -rho.
};

/// Trains the linear SVM (C = `c`) on the crops' HOG descriptors.
BaselineModel train_baseline(const CropSet& crops, int window_w_px, int window_h_px, float box_h_px,
                             double c = 0.01);
Status save_baseline(const BaselineModel& m, const std::string& path);
std::variant<BaselineModel, Status> load_baseline(const std::string& path);

class BaselineDetector {
 public:
  /// Uses cfg's scale range, scale factor, stride, ROI and grouping (no upscaled octave).
  BaselineDetector(const BaselineModel& model, DetectorConfig cfg);
  /// cfg.min_window_h_px against the baseline's smallest window (its window height:
  /// detectMultiScale does not shrink the window): detect() scans from used_px.
  [[nodiscard]] WindowHeightClamp min_window_h_clamp() const {
    return clamp_min_window_h(cfg_.min_window_h_px, model_.window_h_px, 1.0);
  }
  void detect(const cv::Mat& bgr, std::vector<Observation>& out) const;
  /// SVM decision value of one window-size grey crop.
  [[nodiscard]] float score_crop(const cv::Mat& grey_window) const;

 private:
  BaselineModel model_;
  DetectorConfig cfg_;
  mutable cv::HOGDescriptor hog_;
};

}  // namespace twinsight::detect
