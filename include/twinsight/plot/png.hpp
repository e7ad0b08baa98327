// Saving charts. Thread-compatible.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "twinsight/core/status.hpp"

namespace twinsight::plot {

/// Writes `img` as PNG; kIoError naming the path when it cannot.
Status save_png(const cv::Mat& img, const std::string& path);

/// Stacks images of equal width top to bottom (e.g. panels of one figure).
cv::Mat stack_vertically(const std::vector<cv::Mat>& panels);

}  // namespace twinsight::plot
