#include "twinsight/heading/trainer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include <libsvm/svm.h>

namespace twinsight::heading {
namespace {

void quiet(const char* /*unused*/) {}

svm_parameter make_param(double c, double gamma, bool probability, double cache_mb) {
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = RBF;
  p.degree = 3;
  p.gamma = gamma;
  p.coef0 = 0;
  p.cache_size = cache_mb;
  p.eps = 1e-3;
  p.C = c;
  p.nr_weight = 0;
  p.weight_label = nullptr;
  p.weight = nullptr;
  p.nu = 0.5;
  p.p = 0.1;
  p.shrinking = 1;
  p.probability = probability ? 1 : 0;
  return p;
}

/// Deterministic Fisher-Yates (std::shuffle's algorithm is unspecified).
void shuffle(std::vector<int>& v, std::mt19937& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = rng() % i;
    std::swap(v[i - 1], v[j]);
  }
}

/// Stratified fold index per sample.
std::vector<int> make_folds(const std::vector<int>& labels, const std::vector<int>& subset,
                            int folds, std::mt19937& rng) {
  std::vector<int> fold(labels.size(), -1);
  std::vector<std::vector<int>> by_class(kNumClasses);
  for (const int i : subset) by_class[labels[i]].push_back(i);
  int next = 0;
  for (auto& members : by_class) {
    shuffle(members, rng);
    for (const int i : members) fold[i] = (next++) % folds;
  }
  return fold;
}

void check_training_input(const std::vector<std::vector<float>>& features,
                          const std::vector<int>& labels, const FeatureLayout& layout,
                          const TrainOptions& options) {
  layout.validate();
  const int n = static_cast<int>(features.size());
  if (n == 0 || labels.size() != features.size()) {
    throw std::invalid_argument("train_heading_model: need equally many features and labels");
  }
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(features[i].size()) != layout.feature_length()) {
      throw std::invalid_argument("train_heading_model: sample " + std::to_string(i) + " has " +
                                  std::to_string(features[i].size()) + " features, layout needs " +
                                  std::to_string(layout.feature_length()));
    }
    if (labels[i] < 0 || labels[i] >= kNumClasses) {
      throw std::invalid_argument("train_heading_model: label outside 0..9");
    }
  }
  if (options.folds < 2 || options.log2_c.empty() || options.log2_gamma.empty()) {
    throw std::invalid_argument("train_heading_model: need folds >= 2 and a non-empty grid");
  }
}

// All samples, scaled, as libsvm nodes in one block; rows[i] points at sample i's nodes.
std::shared_ptr<std::vector<svm_node>> scaled_nodes(const std::vector<std::vector<float>>& features,
                                                    const FeatureScaling& scaling,
                                                    std::vector<svm_node*>& rows) {
  const int n = static_cast<int>(features.size());
  auto storage = std::make_shared<std::vector<svm_node>>();
  std::vector<std::size_t> start(n);
  std::vector<svm_node> row;
  for (int i = 0; i < n; ++i) {
    std::vector<float> x = features[i];
    scaling.apply(x);
    to_nodes(x, row);
    start[i] = storage->size();
    storage->insert(storage->end(), row.begin(), row.end());
  }
  rows.resize(n);
  for (int i = 0; i < n; ++i) rows[i] = storage->data() + start[i];
  return storage;
}

// What the grid search trains on: every sample, or max_grid_samples drawn from rng (sorted).
std::vector<int> grid_subset(int n, const TrainOptions& options, std::mt19937& rng) {
  std::vector<int> subset(n);
  for (int i = 0; i < n; ++i) subset[i] = i;
  if (options.max_grid_samples > 0 && n > options.max_grid_samples) {
    shuffle(subset, rng);
    subset.resize(options.max_grid_samples);
    std::sort(subset.begin(), subset.end());
  }
  return subset;
}

// The training set of one grid search: the subset's rows, labels and folds.
struct FoldedSet {
  const std::vector<svm_node*>& rows;
  const std::vector<double>& y;
  const std::vector<int>& labels;
  const std::vector<int>& subset;
  const std::vector<int>& fold;
  int folds;
};

// Cross-validated accuracy of `param` over the folds of `set`.
double cv_accuracy(const svm_parameter& param, const FoldedSet& set) {
  int correct = 0, total = 0;
  for (int f = 0; f < set.folds; ++f) {
    std::vector<svm_node*> x;
    std::vector<double> yy;
    for (const int i : set.subset) {
      if (set.fold[i] != f) {
        x.push_back(set.rows[i]);
        yy.push_back(set.y[i]);
      }
    }
    if (x.empty()) continue;
    svm_problem prob{static_cast<int>(x.size()), yy.data(), x.data()};
    svm_model* m = svm_train(&prob, &param);
    for (const int i : set.subset) {
      if (set.fold[i] != f) continue;
      ++total;
      if (std::lround(svm_predict(m, set.rows[i])) == set.labels[i]) ++correct;
    }
    svm_free_and_destroy_model(&m);
  }
  return total > 0 ? static_cast<double>(correct) / total : 0.0;
}

// Fills each grid point's cv_accuracy on options.threads threads; progress is serialized.
void search_grid(std::vector<GridPoint>& grid, const FoldedSet& set, const TrainOptions& options,
                 const ProgressFn& progress) {
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto worker = [&]() {
    for (int g = next++; g < static_cast<int>(grid.size()); g = next++) {
      const svm_parameter param = make_param(std::exp2(grid[g].log2_c),
                                             std::exp2(grid[g].log2_gamma), false, options.cache_mb);
      grid[g].cv_accuracy = cv_accuracy(param, set);
      const int d = ++done;
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, static_cast<int>(grid.size()), grid[g]);
      }
    }
  };
  const int nthreads = std::clamp(options.threads, 1, 64);
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace

HeadingModel train_heading_model(const std::vector<std::vector<float>>& features,
                                 const std::vector<int>& labels, const FeatureLayout& layout,
                                 const TrainOptions& options, TrainReport* report,
                                 const ProgressFn& progress) {
  check_training_input(features, labels, layout, options);
  const int n = static_cast<int>(features.size());
  svm_set_print_string_function(&quiet);

  FeatureScaling scaling = FeatureScaling::fit(features);
  std::vector<svm_node*> rows;
  auto storage = scaled_nodes(features, scaling, rows);
  std::vector<double> y(labels.begin(), labels.end());

  std::mt19937 rng(static_cast<std::uint32_t>(options.seed));
  const std::vector<int> subset = grid_subset(n, options, rng);
  const std::vector<int> fold = make_folds(labels, subset, options.folds, rng);

  std::vector<GridPoint> grid;
  for (const double lc : options.log2_c) {
    for (const double lg : options.log2_gamma) grid.push_back({lc, lg, 0.0});
  }
  search_grid(grid, FoldedSet{rows, y, labels, subset, fold, options.folds}, options, progress);

  GridPoint best = grid.front();
  for (const GridPoint& g : grid) {
    if (g.cv_accuracy > best.cv_accuracy) best = g;  // First of equals: deterministic.
  }

  // Final probability model on all samples, single-threaded (libsvm uses rand()).
  std::srand(static_cast<unsigned>(options.seed));
  const svm_parameter param =
      make_param(std::exp2(best.log2_c), std::exp2(best.log2_gamma), true, options.cache_mb);
  svm_problem prob{n, y.data(), rows.data()};
  if (const char* err = svm_check_parameter(&prob, &param)) {
    throw std::invalid_argument(std::string("train_heading_model: ") + err);
  }
  svm_model* model = svm_train(&prob, &param);
  ModelMetadata meta;
  meta.c = param.C;
  meta.gamma = param.gamma;
  meta.cv_accuracy = best.cv_accuracy;
  meta.folds = options.folds;
  meta.samples = n;
  meta.seed = options.seed;
  meta.trained_from = options.trained_from;
  if (report != nullptr) {
    report->grid = grid;
    report->best = best;
  }
  return HeadingModel(model, storage, layout, std::move(scaling), std::move(meta));
}

}  // namespace twinsight::heading
