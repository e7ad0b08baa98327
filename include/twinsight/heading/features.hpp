// Heading features (docs/heading_foot_geometry.md): dense HOG of the upper part of the
// detector box on the grey channel and on the H channel of HSV, each resized
// to a fixed window, plus the box centre normalised by the image size; and
// the linear [0, 1] scaling of every feature, stored with the model.
// Layout kBodyCells (beyond the paper) adds a coarse colour map of the WHOLE
// box: per cell of a body_cols x body_rows grid, the contrast-normalised grey
// level, the fraction of "accent" pixels (saturated, not field green: the
// robot's coloured parts, e.g. its face) and the fraction of dark pixels
// (black joints and soles). These tell front from back and show the legs.
// Pure; FeatureExtractor and FeatureScaling are immutable after construction
// (thread-compatible: concurrent const calls are safe).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

namespace twinsight::heading {

/// Which features a model uses; stored in the model file (layout id).
enum class LayoutKind : std::uint8_t {
  kPaper,      ///< "paper": grey HOG + hue HOG of the upper box + box centre.
  kBodyCells,  ///< "body_cells": kPaper's features (hue HOG optional) + whole-box colour cells.
};

/// "paper" / "body_cells".
const char* layout_kind_name(LayoutKind kind);
/// Inverse of layout_kind_name; false for an unknown name.
bool parse_layout_kind(const std::string& name, LayoutKind& kind);

/// How features are laid out; stored in the model so that a model and an
/// extractor can be checked against each other. Plain data.
struct FeatureLayout {
  LayoutKind kind = LayoutKind::kPaper;
  int window_px = 32;               ///< Crop resized to window_px x window_px.
  int cell_px = 8;
  int block_px = 16;
  int block_stride_px = 8;
  int nbins = 9;                    ///< Unsigned orientation bins (0..180 deg).
  double crop_top_fraction = 0.5;   ///< Crop = top fraction of the box height.
  int body_cols = 6;                ///< kBodyCells: grid columns over the whole box.
  int body_rows = 12;               ///< kBodyCells: grid rows over the whole box.
  bool hue_hog = true;              ///< kBodyCells may leave out the hue HOG (kPaper: always).

  /// HOG length of one channel.
  [[nodiscard]] int hog_length() const;
  /// Colour-cell features (3 per cell; 0 for kPaper).
  [[nodiscard]] int cell_length() const {
    return kind == LayoutKind::kBodyCells ? 3 * body_cols * body_rows : 0;
  }
  /// HOG channels: grey, and hue unless left out.
  [[nodiscard]] int hog_channels() const {
    return kind == LayoutKind::kBodyCells && !hue_hog ? 1 : 2;
  }
  /// Total: grey HOG [+ hue HOG] + colour cells + 2 (normalised box centre u, v).
  [[nodiscard]] int feature_length() const {
    return hog_channels() * hog_length() + cell_length() + 2;
  }
  /// Throws std::invalid_argument when the numbers do not make a valid HOG.
  void validate() const;
};

enum class CropStatus : std::uint8_t {
  kOk,       ///< The crop lies inside the image.
  kClipped,  ///< Part of the crop lay outside the image; the inside part was used.
  kEmpty,    ///< Nothing of the crop lies inside the image (or bad input); no features.
};

/// Computes raw (unscaled) features. Thread-compatible.
class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureLayout& layout);
  [[nodiscard]] const FeatureLayout& layout() const { return layout_; }

  /// `bgr`: 8-bit 3-channel frame; `box`: detector box in pixels. Fills `out`
  /// with feature_length() floats unless kEmpty. `inside_fraction` (optional)
  /// receives the fraction of the crop area inside the image.
  CropStatus extract(const cv::Mat& bgr, const cv::Rect2f& box, std::vector<float>& out,
                     double* inside_fraction = nullptr) const;

 private:
  FeatureLayout layout_;
  cv::HOGDescriptor hog_;
};

/// Per-feature linear map of [min, max] to [0, 1] (as libsvm's svm-scale).
/// Features with max == min map to 0. Values outside the training range map
/// outside [0, 1] (not clamped). Plain data.
struct FeatureScaling {
  std::vector<float> min;
  std::vector<float> max;

  /// Fits min/max over `samples` (all of one length; at least one).
  static FeatureScaling fit(const std::vector<std::vector<float>>& samples);
  [[nodiscard]] std::size_t size() const { return min.size(); }
  /// Scales in place; `x.size()` must equal size().
  void apply(std::vector<float>& x) const;
};

}  // namespace twinsight::heading
