#include "twinsight/plot/png.hpp"

#include <opencv2/imgcodecs.hpp>

namespace twinsight::plot {

Status save_png(const cv::Mat& img, const std::string& path) {
  if (img.empty()) return Status::error(StatusCode::kInvalidInput, path + ": empty image");
  try {
    if (!cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 6})) {
      return Status::error(StatusCode::kIoError, path + ": cannot write PNG");
    }
  } catch (const cv::Exception& e) {
    return Status::error(StatusCode::kIoError, path + ": cannot write PNG: " + e.what());
  }
  return Status::ok();
}

cv::Mat stack_vertically(const std::vector<cv::Mat>& panels) {
  std::vector<cv::Mat> ok;
  for (const auto& p : panels) {
    if (!p.empty()) ok.push_back(p);
  }
  if (ok.empty()) return {};
  cv::Mat out;
  cv::vconcat(ok, out);
  return out;
}

}  // namespace twinsight::plot
