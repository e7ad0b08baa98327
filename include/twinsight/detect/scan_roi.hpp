// The image region a detector scans, from its configuration. Pure.
#pragma once
#include <opencv2/core/types.hpp>

#include "twinsight/detect/detector.hpp"

namespace twinsight::detect {

/// The part of a cols x rows image to scan: cfg.roi_px ([x, y, w, h], when given)
/// clipped to the image, then the rows above cfg.roi_v_min_px cut off. May be empty.
cv::Rect scan_roi(const DetectorConfig& cfg, int cols, int rows);

}  // namespace twinsight::detect
