// Runtime heading stage: features of the detector box -> SVM probabilities ->
// continuous relative heading rho with a confidence. Immutable after load:
// estimate() is const and safe to call concurrently (thread-compatible).
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "twinsight/core/observation.hpp"
#include "twinsight/heading/features.hpp"
#include "twinsight/heading/model.hpp"

namespace twinsight::heading {

enum class HeadingStatus : std::uint8_t {
  kOk,
  kClipped,      ///< Box partly outside the image: estimated from the inside part;
                 ///< confidence scaled by the inside fraction.
  kOutsideImage, ///< Nothing usable inside the image (or empty frame): no heading.
};

class HeadingEstimator {
 public:
  /// Loads PREFIX.svm + PREFIX.yaml (see model.hpp). Throws HeadingModelError.
  static HeadingEstimator load(const std::string& model_path);
  explicit HeadingEstimator(HeadingModel model);

  /// Fills obs.has_heading, rel_heading_rad (rho, wrapped) and
  /// heading_confidence ([0, 1]) from `bgr` (8-bit BGR) and obs.box. On
  /// kOutsideImage has_heading = false and confidence = 0. Never throws.
  /// With `prediction`, also stores the full prediction there.
  HeadingStatus estimate(const cv::Mat& bgr, Observation& obs,
                         HeadingPrediction* prediction = nullptr) const;
  /// Same, returning the full prediction (probabilities per class).
  HeadingStatus predict(const cv::Mat& bgr, const cv::Rect2f& box, HeadingPrediction& out) const;

  [[nodiscard]] const HeadingModel& model() const { return *model_; }

 private:
  std::shared_ptr<const HeadingModel> model_;
  FeatureExtractor extractor_;
};

}  // namespace twinsight::heading
