// Trained heading classifier: a libsvm C-SVC (RBF, probability outputs) plus
// its feature layout and [0, 1] scaling. Stored as two files beside each other:
//   PREFIX.svm   libsvm model (svm_save_model)
//   PREFIX.yaml  cv::FileStorage: format_version, feature layout (with its id),
//                feature_length, scale_min/scale_max, classes, metadata
// Classes (docs/heading_foot_geometry.md): 10 classes of 36 deg; class k is centred on
// k * 36 deg of the relative heading rho (rho = pi: faces the camera).
// Immutable after load/train: concurrent predict() calls are safe
// (thread-compatible). Loading throws HeadingModelError naming the file.
#pragma once
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "twinsight/heading/features.hpp"

struct svm_model;
struct svm_node;

namespace twinsight::heading {

constexpr int kNumClasses = 10;
/// Written by save(); load() reads 1 (the paper's layout, no layout id) to this.
constexpr int kModelFormatVersion = 2;

/// Centre of class k (k * 36 deg), wrapped to (-pi, pi].
double class_centre_rad(int k);
/// Class of a relative heading: the nearest class centre.
int heading_class(double rel_heading_rad);

class HeadingModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Training provenance stored in the YAML. Plain data.
struct ModelMetadata {
  double c = 0.0;
  double gamma = 0.0;
  double cv_accuracy = 0.0;   ///< Mean k-fold accuracy of the chosen (C, gamma).
  int folds = 0;
  int samples = 0;
  int seed = 0;
  std::string trained_from;   ///< e.g. the sequence folders.
};

/// Per-class probabilities and the continuous heading made from them. Plain data.
struct HeadingPrediction {
  std::array<double, kNumClasses> probability{};  ///< Indexed by class k.
  int best_class = 0;
  double rel_heading_rad = 0.0;  ///< Circular mean of the class centres weighted by probability.
  double confidence = 0.0;       ///< Resultant length of that mean, in [0, 1].
};

class HeadingModel {
 public:
  HeadingModel(const HeadingModel&) = delete;
  HeadingModel& operator=(const HeadingModel&) = delete;
  HeadingModel(HeadingModel&&) noexcept;
  HeadingModel& operator=(HeadingModel&&) noexcept;
  ~HeadingModel();

  /// Loads PREFIX.svm + PREFIX.yaml; `path` may be the prefix or either file.
  /// Throws HeadingModelError for missing/corrupt files, a format version
  /// outside 1..kModelFormatVersion, an unknown layout id, a model without probability outputs, or
  /// a feature length that disagrees with the layout / scaling / SVs.
  static HeadingModel load(const std::string& path);
  /// Writes PREFIX.svm and PREFIX.yaml. Throws HeadingModelError on failure.
  void save(const std::string& prefix) const;

  /// Takes ownership of `model` (from svm_train on nodes kept in `storage`).
  HeadingModel(svm_model* model, std::shared_ptr<const std::vector<svm_node>> storage,
               FeatureLayout layout, FeatureScaling scaling, ModelMetadata meta);

  [[nodiscard]] const FeatureLayout& layout() const { return layout_; }
  [[nodiscard]] const FeatureScaling& scaling() const { return scaling_; }
  [[nodiscard]] const ModelMetadata& metadata() const { return meta_; }

  /// Predicts from RAW features (scaling applied here). `raw.size()` must be
  /// layout().feature_length(); otherwise returns false.
  bool predict(const std::vector<float>& raw, HeadingPrediction& out) const;
  /// Class label only (no probabilities) from already SCALED features.
  [[nodiscard]] int predict_class_scaled(const std::vector<float>& scaled) const;

 private:
  HeadingModel() = default;
  void check();
  svm_model* model_ = nullptr;
  std::shared_ptr<const std::vector<svm_node>> storage_;
  FeatureLayout layout_;
  FeatureScaling scaling_;
  ModelMetadata meta_;
  std::array<int, kNumClasses> label_to_slot_{};  ///< svm_get_labels order.
};

/// Dense -> libsvm sparse nodes (zeros skipped, index from 1, terminated by -1).
void to_nodes(const std::vector<float>& x, std::vector<svm_node>& out);

}  // namespace twinsight::heading
