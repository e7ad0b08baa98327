// Heading SVM training: k-fold cross-validated grid search over (C, gamma)
// for a libsvm C-SVC with RBF kernel, then a final probability model on all
// samples. Offline only; runs the grid points on `threads` std::threads.
//
// Folds are our own (stratified by class, drawn from a seeded std::mt19937)
// rather than svm_cross_validation's: libsvm's draws its fold permutation
// from the global rand(), so two threads calling it would interleave and the
// result would depend on scheduling. svm_train itself (C-SVC without
// probability) keeps all state per call and is safe on separate problems in
// parallel; the final probability training (which calls rand()) runs alone
// after srand(seed). Deterministic for a fixed seed and any thread count.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "twinsight/heading/model.hpp"

namespace twinsight::heading {

struct TrainOptions {
  int folds = 5;
  int seed = 1;
  int threads = 2;
  std::vector<double> log2_c = {1, 3, 5, 7, 9};
  std::vector<double> log2_gamma = {-9, -7, -5, -3, -1};
  /// Grid search on at most this many samples (stratified subsample; 0 = all).
  int max_grid_samples = 0;
  double cache_mb = 200.0;
  std::string trained_from;
};

struct GridPoint {
  double log2_c = 0.0;
  double log2_gamma = 0.0;
  double cv_accuracy = 0.0;  ///< Fraction of held-out samples whose class was right.
};

struct TrainReport {
  std::vector<GridPoint> grid;  ///< In grid order (C outer, gamma inner).
  GridPoint best;
};

/// Called after each grid point (from worker threads, serialised by a mutex).
using ProgressFn = std::function<void(int done, int total, const GridPoint& point)>;

/// `features`: RAW feature vectors (all of layout.feature_length()); `labels`:
/// classes 0..9. Throws std::invalid_argument on inconsistent input.
HeadingModel train_heading_model(const std::vector<std::vector<float>>& features,
                                 const std::vector<int>& labels, const FeatureLayout& layout,
                                 const TrainOptions& options, TrainReport* report = nullptr,
                                 const ProgressFn& progress = {});

}  // namespace twinsight::heading
