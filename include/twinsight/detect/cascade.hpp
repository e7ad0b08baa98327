// The cascade model: stages of Gentle-AdaBoost weak learners on HOG block
// features, its evaluation on one window, and its versioned file format
// (cv::FileStorage YAML, docs/detector.md). Plain data + pure functions;
// thread-compatible.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "twinsight/core/status.hpp"
#include "twinsight/detect/hog.hpp"

namespace twinsight::detect {

constexpr int kCascadeFormatVersion = 1;

/// Pyramid geometry shared by trainer and runtime: octave k holds the image
/// at 2^-k, scanned with window scales in [kMinWindowScale, 2 kMinWindowScale).
constexpr double kMinWindowScale = 0.8;

/// Whether a scan adds an octave of the image upscaled 2x (bilinear) below octave 0, for
/// windows smaller than kMinWindowScale x the base window (docs/detector.md, "Upscaled octave").
enum class UpscaleOctave : std::uint8_t {
  kOff,  ///< Octaves 0, 1, ...: the smallest window is kMinWindowScale x the base window.
  kOn,   ///< Octave -1 (2x) too: windows down to kMinWindowScale / 2 x the base window.
};

/// The smallest window height, relative to the base window, that a scan reaches.
inline double min_window_scale(UpscaleOctave up) {
  return up == UpscaleOctave::kOn ? 0.5 * kMinWindowScale : kMinWindowScale;
}

/// A requested smallest window height against the smallest window a scan reaches
/// (min_scale x the base window height): scans start at used_px. Plain data.
struct WindowHeightClamp {
  double given_px = 0.0;  ///< As configured or given on the command line.
  double used_px = 0.0;   ///< max(given_px, min_scale x window_h_px).
  double min_scale = kMinWindowScale;
  int window_h_px = 0;    ///< The model's base window height.
  [[nodiscard]] bool raised() const { return used_px > given_px; }
};

/// The clamp a scan of a model with base window height `window_h_px` applies; the
/// smallest window is `min_scale` x window_h_px (kMinWindowScale, or min_window_scale()).
WindowHeightClamp clamp_min_window_h(double given_px, int window_h_px,
                                     double min_scale = kMinWindowScale);

/// "FLAG GIVEN is below the smallest window height the model scans (S x its WINDOW px
/// window): using USED px"; empty when nothing was raised. For the caller to print.
std::string clamp_warning(const std::string& flag, const WindowHeightClamp& c);

/// Octave and in-octave window scale for a window `rel` times the base window.
inline void octave_of(double rel, int& octave, double& scale) {
  octave = 0;
  scale = rel;
  while (scale >= 2.0 * kMinWindowScale - 1e-9) {
    scale *= 0.5;
    ++octave;
  }
}

/// As octave_of(), and with the upscaled octave on, a window under kMinWindowScale x the base
/// window goes to octave -1 (the image at 2x) with scale 2 rel: every scale stays in
/// [kMinWindowScale, 2 kMinWindowScale) for rel >= min_window_scale(kOn).
inline void octave_of(double rel, UpscaleOctave up, int& octave, double& scale) {
  if (up == UpscaleOctave::kOn && rel < kMinWindowScale - 1e-9) {
    octave = -1;
    scale = 2.0 * rel;
    return;
  }
  octave_of(rel, octave, scale);
}

enum class WeakKind : std::uint8_t {
  kStump,   ///< Regression stump on one block component.
  kLinear,  ///< Zhu's linear classifier on the whole 36-D block, then a stump.
};

/// f(x) = (value(x) <= threshold) ? left : right, where value is one
/// component (kStump) or the projection weights . v (kLinear).
struct WeakLearner {
  WeakKind kind = WeakKind::kStump;
  int block = 0;                ///< Index into CascadeModel::blocks.
  int component = 0;            ///< 0..35 (kStump).
  std::vector<float> weights;   ///< 36 (kLinear).
  float threshold = 0.0F;
  float left = 0.0F;
  float right = 0.0F;
};

/// A window passes a stage when the sum of its weak outputs >= threshold.
struct Stage {
  std::vector<WeakLearner> weak;
  float threshold = 0.0F;
};

struct CascadeModel {
  int window_w_px = 32;
  int window_h_px = 64;
  /// Where a ground-truth box sits in the window (base window pixels): its
  /// height maps to box_h_px, its centre to the window centre; box width used
  /// for output boxes = box_h_px * box_aspect.
  float box_h_px = 52.0F;
  float box_aspect = 0.45F;
  std::vector<Block> blocks;
  std::vector<Stage> stages;
  std::map<std::string, std::string> metadata;  ///< Training metadata (seed, data, counts, time).
};

/// Per-scale block placement for evaluating many windows of one table.
struct ScaledModel {
  double scale = 1.0;
  std::vector<ScaledBlock> blocks;  ///< Parallel to CascadeModel::blocks.
  /// Per stage, per weak learner i: sum over j > i of max(left_j, right_j)
  /// (early rejection bound; empty = no early rejection).
  std::vector<std::vector<float>> rest_max;
};

ScaledModel scale_model(const CascadeModel& m, double scale, int row_stride);

/// weights . v over 36 dims, in a fixed summation order (trainer and runtime
/// use this same function, so their values agree bit for bit).
float linear_projection(const float* weights, const float* v);

/// Output of one weak learner on the window at `origin`.
float eval_weak(const WeakLearner& w, const std::uint32_t* origin, const ScaledBlock& sb);

/// Runs the first `num_stages` stages (-1 = all). Returns the number of stages
/// passed; `score` = sum of the last evaluated stage minus its threshold
/// (for a rejected window a negative upper bound of it: a stage stops as soon
/// as the best outputs of its remaining learners cannot reach its threshold).
int eval_cascade(const CascadeModel& m, const ScaledModel& sm, const std::uint32_t* origin,
                 int num_stages, float& score);

/// Writes the model; Status kIoError when the file cannot be written.
Status save_cascade(const CascadeModel& m, const std::string& path);
/// Reads a model written by save_cascade. Errors (missing, unreadable,
/// corrupt, truncated, other format_version, inconsistent) give a Status
/// whose message names the file and the problem.
std::variant<CascadeModel, Status> load_cascade(const std::string& path);

}  // namespace twinsight::detect

namespace twinsight::detect {

/// The output box of a window (image px): centre = window centre, height =
/// box_h_px * scale, width = height * box_aspect.
cv::Rect2f window_to_box(const CascadeModel& m, const cv::Rect2f& window);
/// The window (image px) whose ground-truth box is `box` (by height and centre).
cv::Rect2f box_to_window(const CascadeModel& m, const cv::Rect2f& box);
/// Intersection over union of two boxes (0 when both are empty).
float box_iou(const cv::Rect2f& a, const cv::Rect2f& b);

}  // namespace twinsight::detect
