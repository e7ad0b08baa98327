#include "twinsight/heading/estimator.hpp"

#include <vector>

namespace twinsight::heading {

HeadingEstimator HeadingEstimator::load(const std::string& model_path) {
  return HeadingEstimator(HeadingModel::load(model_path));
}

HeadingEstimator::HeadingEstimator(HeadingModel model)
    : model_(std::make_shared<const HeadingModel>(std::move(model))),
      extractor_(model_->layout()) {}

HeadingStatus HeadingEstimator::predict(const cv::Mat& bgr, const cv::Rect2f& box,
                                        HeadingPrediction& out) const {
  thread_local std::vector<float> features;
  double inside = 0.0;
  const CropStatus crop = extractor_.extract(bgr, box, features, &inside);
  if (crop == CropStatus::kEmpty || !model_->predict(features, out)) {
    out = HeadingPrediction{};
    return HeadingStatus::kOutsideImage;
  }
  if (crop == CropStatus::kClipped) {
    out.confidence *= inside;
    return HeadingStatus::kClipped;
  }
  return HeadingStatus::kOk;
}

HeadingStatus HeadingEstimator::estimate(const cv::Mat& bgr, Observation& obs,
                                         HeadingPrediction* prediction) const {
  HeadingPrediction local;
  HeadingPrediction& p = prediction != nullptr ? *prediction : local;
  const HeadingStatus s = predict(bgr, obs.box, p);
  obs.has_heading = s != HeadingStatus::kOutsideImage;
  obs.rel_heading_rad = obs.has_heading ? p.rel_heading_rad : 0.0;
  obs.heading_confidence = obs.has_heading ? p.confidence : 0.0;
  return s;
}

}  // namespace twinsight::heading
