// Cascade trainer: positives cropped from labelled robots (the paper's
// augmentation), negatives mined from robot-free windows, one Gentle-AdaBoost
// stage after another until the stage targets hold, hard negatives mined
// between stages with the cascade so far. Offline only: uses up to
// `threads` std::threads internally (mining, weak-learner search); the call
// itself is thread-compatible. Deterministic for a given seed and thread count.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/detect/cascade.hpp"
#include "twinsight/detect/labels.hpp"

namespace twinsight::detect {

/// How a stage's threshold is placed once its learners meet both targets.
enum class StageThreshold {
  kHitRate,  ///< Highest threshold keeping min_hit_rate of the positives (Viola-Jones).
  kFpRate,   ///< Lowest threshold keeping the FP rate <= max_fp_rate: hit rate >= min_hit_rate.
};

/// What happens to a stage's negatives that the finished stage still accepts.
enum class NegativeReuse {
  kNone,   ///< Every stage mines all its negatives afresh.
  kCarry,  ///< They start the next stage's set (bootstrapping); the rest is mined.
};

struct TrainerConfig {
  int stages = 20;
  int positives = 500;             ///< Per stage.
  int negatives = 1000;            ///< Per stage.
  double min_hit_rate = 0.995;     ///< Per-stage target on the training positives.
  double max_fp_rate = 0.5;        ///< Per-stage target on the training negatives.
  int max_weak_per_stage = 80;
  StageThreshold stage_threshold = StageThreshold::kHitRate;
  NegativeReuse negative_reuse = NegativeReuse::kNone;
  WeakKind learner = WeakKind::kLinear;
  int candidates_per_round = 48;   ///< Blocks sampled per boosting round (x3 for stumps).
  int window_w_px = 32;
  int window_h_px = 64;
  float box_h_px = 52.0F;          ///< Robot box height inside the window.
  double min_visible_fraction = 0.7;
  int min_box_h_px = 16;           ///< Smaller labelled robots are not used as positives.
  // Augmentation (paper): rotation, mirroring, occlusion cuts.
  double max_rotation_deg = 15.0;
  double occlusion_probability = 0.3;
  double max_cut_fraction = 0.3;   ///< Of the box, from the bottom, left or right.
  // Placement jitter of augmented positives (0 = off): the robot's centre moves by
  // up to +-max_shift_px base-window px, its size by a factor in
  // [1 / (1 + max_scale_jitter), 1 + max_scale_jitter] (log-uniform), as the
  // runtime's stride and scale steps place windows off the robot's centre.
  double max_shift_px = 0.0;
  double max_scale_jitter = 0.0;
  // Negative windows (mining), window heights in image px.
  int min_negative_window_h_px = 104;
  int max_negative_window_h_px = 600;
  /// Windows mining evaluates per stage at most (coarse screens + full
  /// cascades); training stops when they hold too few negatives.
  std::int64_t max_mining_windows = 2'000'000'000;
  // Mining scans training images with the runtime's grid (DetectorConfig's
  // scale_factor, stride_px, coarse_stride_px, refine_stages).
  double mining_scale_factor = 1.2;
  int mining_stride_px = 2;
  int mining_coarse_stride_px = 8;
  int mining_refine_stages = 3;
  /// Wall-time budget of the boosting loop, seconds (0 = none): no stage
  /// starts, and mining stops, once it is spent; the stages done are kept.
  double max_train_seconds = 0.0;
  int threads = 2;
  std::uint64_t seed = 1;
};

struct StageReport {
  int stage = 0;               ///< From 0.
  int weak = 0;                ///< Weak learners in the stage.
  double hit_rate = 0.0;       ///< On this stage's training positives.
  double fp_rate = 0.0;        ///< On this stage's training negatives.
  double acceptance = 1.0;     ///< Fraction of scanned negative windows the cascade so far passed.
  int positives = 0;
  int negatives = 0;
  int carried_negatives = 0;   ///< Of `negatives`: kept from the previous stage (kCarry).
  std::int64_t scanned_windows = 0;  ///< Windows mining evaluated for this stage.
  double mining_seconds = 0.0; ///< Wall time of the mining part.
  double seconds = 0.0;        ///< Wall time of the stage (mining + boosting).
};

struct TrainResult {
  CascadeModel model;
  std::vector<StageReport> reports;
  std::string stop_reason;     ///< "stages done" or why training stopped early.
  double seconds = 0.0;
  int source_positives = 0;    ///< Labelled robots used.
};

/// Progress callback: called after each stage with the report and an
/// estimate of the seconds left.
using TrainProgress = std::function<void(const StageReport&, int total_stages, double eta_s)>;

/// min_negative_window_h_px against the trained window's smallest scale: mining scans from
/// used_px (the caller reports a raised value).
WindowHeightClamp mining_min_window_h(const TrainerConfig& cfg);

/// Trains a cascade. Throws std::invalid_argument when there are no usable
/// positives or no negative images.
TrainResult train_cascade(const std::vector<LabeledImage>& data, const TrainerConfig& cfg,
                          const TrainProgress& progress = {});

/// Training crops for other learners (the baseline): grey window-size crops
/// (window_w_px x window_h_px) of augmented positives and random negatives.
struct CropSet {
  std::vector<cv::Mat> positives;
  std::vector<cv::Mat> negatives;
  float box_aspect = 0.45F;
};
CropSet make_crops(const std::vector<LabeledImage>& data, const TrainerConfig& cfg);

}  // namespace twinsight::detect
