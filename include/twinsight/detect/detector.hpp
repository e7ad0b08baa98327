// Runtime robot detector: multi-scale sliding window of the HOG cascade over
// an image pyramid (octaves, each with one integral HOG; window scales
// within an octave), early rejection, grouping + non-maximum suppression
// giving one box per robot. Owned by the pipeline thread: thread-compatible
// (detect() reuses internal buffers; one Detector must not be used by two
// threads at once).
#pragma once
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/observation.hpp"
#include "twinsight/core/status.hpp"
#include "twinsight/detect/cascade.hpp"

namespace twinsight::detect {

struct DetectorConfig {
  std::string model_path;          ///< Empty: default_model_path().
  double min_window_h_px = 104.0;  ///< Smallest scanned window height (104: from the half-res octave).
  double max_window_h_px = 720.0;  ///< Largest scanned window height.
  double scale_factor = 1.2;       ///< Between window heights, > 1.
  int stride_px = 2;               ///< Window step in base-window px (scales with the window).
  /// Coarse-to-fine screening: windows on a coarse_stride_px grid run the
  /// first refine_stages stages; the stride_px windows of the grid cells
  /// around a passing one run the whole cascade. 0 (or <= stride_px): every
  /// stride_px window runs the whole cascade.
  int coarse_stride_px = 8;
  int refine_stages = 5;           ///< Stages a coarse window must pass to be refined.
  int roi_v_min_px = 0;            ///< Rows above are not scanned (e.g. the horizon).
  std::vector<double> roi_px;      ///< [x, y, w, h] rectangle to scan; empty = whole image.
  double nms_iou = 0.4;            ///< Windows grouped / boxes suppressed above this IoU.
  int min_neighbors = 2;           ///< Raw windows needed for a detection.
  double min_score = 0.0;          ///< Detections with a lower score are dropped.
  /// kOn: windows below kMinWindowScale x the model's window (51.2 px for the shipped 64 px
  /// window) are scanned on the image upscaled 2x, down to half that; kOff: min_window_h_px is
  /// raised to it (min_window_h_clamp()). No effect while min_window_h_px >= 51.2.
  UpscaleOctave upscale_octave = UpscaleOctave::kOn;
};

/// detector: { model_path, min_window_h_px, max_window_h_px, scale_factor,
/// stride_px, coarse_stride_px, refine_stages, roi_v_min_px, roi_px: [x,y,w,h], nms_iou, min_neighbors,
/// min_score, upscale_octave: none | 2x }
DetectorConfig parse_detector_config(const config::Map& m);
/// The `detector:` section's keys.
const config::Section<DetectorConfig>& detector_config_schema();

/// The model shipped with twinsight: models/detector.yml under data_layout().data_dir
/// (installed share dir or the source tree's data/, core/paths.hpp).
std::string default_model_path();

/// One window the whole cascade accepted (image px).
struct RawHit {
  cv::Rect2f box;
  float margin = 0.0F;  ///< Last stage sum minus its threshold (>= 0).
};

/// Groups raw hits (greedy by margin; IoU >= nms_iou joins a group, box =
/// mean of the group), drops groups under min_neighbors, then suppresses
/// boxes overlapping a better one (IoU > nms_iou or 70 % of the smaller box
/// covered). Score = group size + tanh(best margin).
std::vector<Observation> group_hits(std::vector<RawHit> hits, double nms_iou, int min_neighbors,
                                    double min_score);

class Detector {
 public:
  Detector(CascadeModel model, DetectorConfig cfg);

  /// Loads the model named by cfg (kNotFound / kInvalidInput with a message on failure).
  static std::variant<Detector, Status> create(const DetectorConfig& cfg);

  /// Replaces `out` with the robots found in `bgr` (8-bit BGR or grey). Empty,
  /// tiny or odd-sized images give no detections.
  void detect(const cv::Mat& bgr, std::vector<Observation>& out) const;
  /// Windows accepted by the cascade, before grouping.
  void detect_raw(const cv::Mat& bgr, std::vector<RawHit>& hits) const;

  [[nodiscard]] const CascadeModel& model() const { return model_; }
  [[nodiscard]] const DetectorConfig& config() const { return cfg_; }
  /// config().min_window_h_px against the smallest window the scan reaches (with or without
  /// the upscaled octave): detect() scans from used_px.
  [[nodiscard]] WindowHeightClamp min_window_h_clamp() const {
    return clamp_min_window_h(cfg_.min_window_h_px, model_.window_h_px,
                              min_window_scale(cfg_.upscale_octave));
  }
  /// Windows evaluated by the last detect call (for benchmarks).
  [[nodiscard]] long long last_window_count() const { return last_windows_; }

 private:
  CascadeModel model_;
  DetectorConfig cfg_;
  mutable cv::Mat grey_;
  /// The pyramid level of `octave` (-1: the 2x upscale), built on first use; empty when the
  /// level would be smaller than 2 x 2.
  const cv::Mat& level(int octave) const;

  mutable std::vector<cv::Mat> levels_;  ///< levels_[k]: the image halved k times.
  mutable cv::Mat upscaled_;             ///< The image at 2x (octave -1), when scanned.
  mutable IntegralHog hog_;
  mutable std::vector<std::uint8_t> pass_;  ///< Coarse grid: passed refine_stages.
  mutable long long last_windows_ = 0;
};

}  // namespace twinsight::detect
