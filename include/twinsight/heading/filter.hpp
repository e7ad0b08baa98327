// Temporal heading filter (beyond the paper): a discrete Bayes filter over
// the robot's absolute (field-frame) heading, one per tracklet. Robots turn
// at a bounded rate, so the per-frame SVM class probabilities of the same
// robot are fused over the tracklet's frames:
//   predict  posterior <- posterior (*) wrapped Gaussian, sigma = turn_rate_std_rad_s * dt,
//            mixed with reset_rate_per_s * dt of the uniform (a quick turn or a
//            wrong start can always be left);
//   update   posterior <- posterior * L^weight, L(psi) = floor + (1 - floor) *
//            sum_k p_k exp(kappa (cos(psi - offset - c_k) - 1)), kappa = 1 / std^2: a
//            von Mises kernel on each class centre c_k, weighted by the SVM probability
//            p_k, with offset = psi_obs + bearing (geometry::relative_to_absolute).
//            Neighbouring kernels merge, so the product over frames peaks between
//            class centres where the probabilities say so (a piecewise-linear
//            likelihood would snap every estimate to a class centre).
// The estimate is the circular mean of the posterior within +-half_window of its
// most probable bin (a front/back two-mode posterior does not average to a side
// view); its confidence is the posterior mass in +-18 deg of that estimate.
// Pure math, thread-compatible; a bank is owned by the pipeline thread.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/heading/model.hpp"

namespace twinsight::heading {

/// Config key `heading.filter`.
struct HeadingFilterConfig {
  bool enabled = true;
  int bins = 72;                      ///< Discretisation of the absolute heading, [12, 360].
  double turn_rate_std_rad_s = 2.0;   ///< Std of the heading change per second of dt.
  double reset_rate_per_s = 0.5;      ///< Uniform mixed in per second, [0, 10].
  double likelihood_floor = 0.1;      ///< Outlier floor of the likelihood, [0, 1].
  double class_kernel_std_rad = 0.45; ///< Width of each class's kernel, [0.05, 2].
  double half_window_rad = 0.8;       ///< Mode neighbourhood of the estimate, (0, pi].
  double max_dt_s = 1.0;              ///< Longer gaps restart the filter.
  /// Bank output: the frame's raw (per-frame) heading when it lies within this
  /// of the filtered one, else the filtered one; 0 = always the filtered one.
  double raw_gate_rad = 0.3;
};
/// Reads the keys above (names as the fields) and calls m.finish().
HeadingFilterConfig parse_heading_filter_config(const config::Map& m);
/// The `heading.filter:` section's keys.
const config::Section<HeadingFilterConfig>& heading_filter_config_schema();

enum class HeadingSource : std::uint8_t {
  kFiltered,  ///< The filter's estimate.
  kRaw,       ///< The frame's own estimate, kept by raw_gate_rad.
};

/// One filtered heading. Plain data.
struct FilteredHeading {
  TimeNs stamp_ns = 0;
  double abs_heading_rad = 0.0;  ///< Field frame, wrapped to (-pi, pi].
  double rel_heading_rad = 0.0;  ///< wrap(abs - offset) with the update's offset (rho).
  double confidence = 0.0;       ///< Posterior mass within 18 deg of the estimate, [0, 1].
  HeadingSource source = HeadingSource::kFiltered;
};

/// The filter of one robot. Thread-compatible.
class HeadingBayesFilter {
 public:
  explicit HeadingBayesFilter(const HeadingFilterConfig& cfg);

  /// Fuses one frame's class probabilities (`p`, indexed by class, of rho)
  /// seen at `offset_rad` (absolute = rho + offset) at `stamp`, with `weight`
  /// in [0, 1] tempering the likelihood (0 = predict only). Stamps not after the
  /// previous one give dt = 0; a gap over max_dt_s restarts from uniform.
  FilteredHeading update(TimeNs stamp, const std::array<double, kNumClasses>& p,
                         double offset_rad, double weight);
  [[nodiscard]] FilteredHeading estimate() const;
  [[nodiscard]] const std::vector<double>& posterior() const { return post_; }
  [[nodiscard]] int updates() const { return updates_; }

 private:
  void predict(double dt_s);
  HeadingFilterConfig cfg_;
  std::vector<double> post_;
  std::vector<double> scratch_;
  TimeNs stamp_ = 0;
  int updates_ = 0;
};

/// Filters per tracklet id (the pipeline writes each output into the tracker's newest
/// sample: track::Tracker::amend_newest_heading). Owned by the pipeline thread.
class HeadingFilterBank {
 public:
  explicit HeadingFilterBank(const HeadingFilterConfig& cfg) : cfg_(cfg) {}
  /// Updates (creating when new) the filter of tracklet `id` with `raw`'s class
  /// probabilities (see HeadingBayesFilter::update) and returns the output:
  /// filtered, or raw.rel_heading_rad under raw_gate_rad.
  FilteredHeading update(int id, TimeNs stamp, const HeadingPrediction& raw, double offset_rad,
                         double weight);
  /// Drops the filters of ids not in `live_ids`.
  void retain(const std::vector<int>& live_ids);
  [[nodiscard]] std::size_t size() const { return filters_.size(); }
  [[nodiscard]] const HeadingFilterConfig& config() const { return cfg_; }

 private:
  HeadingFilterConfig cfg_;
  std::map<int, HeadingBayesFilter> filters_;
};

}  // namespace twinsight::heading
