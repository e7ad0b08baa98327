#include "twinsight/detect/scan_roi.hpp"

#include <algorithm>

namespace twinsight::detect {

cv::Rect scan_roi(const DetectorConfig& cfg, int cols, int rows) {
  cv::Rect roi(0, 0, cols, rows);
  if (cfg.roi_px.size() == 4) {
    roi &= cv::Rect(static_cast<int>(cfg.roi_px[0]), static_cast<int>(cfg.roi_px[1]),
                    static_cast<int>(cfg.roi_px[2]), static_cast<int>(cfg.roi_px[3]));
  }
  if (cfg.roi_v_min_px > roi.y) {
    const int bottom = roi.y + roi.height;
    roi.y = std::min(cfg.roi_v_min_px, bottom);
    roi.height = bottom - roi.y;
  }
  return roi;
}

}  // namespace twinsight::detect
