#include "twinsight/heading/filter.hpp"

#include <algorithm>
#include <cmath>

#include "twinsight/core/angle.hpp"

namespace twinsight::heading {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
const double kConfidenceHalfRad = deg_to_rad(18.0);

double bin_centre(int i, int bins) { return wrap_angle(kTwoPi * i / bins); }

/// Smooth class likelihood at rho: sum_k p_k exp(kappa (cos(rho - c_k) - 1)), a
/// von Mises kernel per class centre c_k (kernels of neighbouring classes merge,
/// so two neighbours sharing the probability peak in between, not on a centre).
double class_likelihood_at(const std::array<double, kNumClasses>& p, double rho, double kappa) {
  double l = 0.0;
  for (int k = 0; k < kNumClasses; ++k) {
    l += p[static_cast<std::size_t>(k)] * std::exp(kappa * (std::cos(rho - class_centre_rad(k)) - 1.0));
  }
  return l;
}

void normalise(std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  if (!(s > 0.0) || !std::isfinite(s)) {
    std::fill(v.begin(), v.end(), 1.0 / static_cast<double>(v.size()));
    return;
  }
  for (double& x : v) x /= s;
}

}  // namespace

const config::Section<HeadingFilterConfig>& heading_filter_config_schema() {
  using F = HeadingFilterConfig;
  static const auto s =
      config::Section<F>()
          .flag("enabled", &F::enabled,
                "report the filtered heading per detection (raw kept in raw_headings()); false: "
                "raw per-frame heading")
          .number("bins", &F::bins, 12, 360, "", "absolute-heading bins")
          .number("turn_rate_std_rad_s", &F::turn_rate_std_rad_s, 0.0, 50.0, "rad/s",
                  "heading change std per second of dt")
          .number("reset_rate_per_s", &F::reset_rate_per_s, 0.0, 10.0, "1/s",
                  "uniform mixed in per second")
          .number("likelihood_floor", &F::likelihood_floor, 0.0, 1.0, "",
                  "outlier floor of the per-frame likelihood")
          .number("class_kernel_std_rad", &F::class_kernel_std_rad, 0.05, 2.0, "rad",
                  "von Mises kernel width per class")
          .number("half_window_rad", &F::half_window_rad, 0.01, kPi, "rad",
                  "mode neighbourhood of the estimate")
          .number("max_dt_s", &F::max_dt_s, 0.01, 60.0, "s", "longer gaps restart the filter")
          .number("raw_gate_rad", &F::raw_gate_rad, 0.0, kPi, "rad",
                  "report the raw heading when within this of the filtered one (0 = always "
                  "filtered)");
  return s;
}

HeadingFilterConfig parse_heading_filter_config(const config::Map& m) {
  return heading_filter_config_schema().parse(m);
}

HeadingBayesFilter::HeadingBayesFilter(const HeadingFilterConfig& cfg)
    : cfg_(cfg),
      post_(static_cast<std::size_t>(std::max(cfg.bins, 1)), 1.0 / std::max(cfg.bins, 1)),
      scratch_(post_.size()) {}

void HeadingBayesFilter::predict(double dt_s) {
  if (dt_s <= 0.0) return;
  const int n = static_cast<int>(post_.size());
  const double bin_w = kTwoPi / n;
  const double sigma = cfg_.turn_rate_std_rad_s * dt_s;
  const int half = std::min(n / 2, static_cast<int>(std::ceil(4.0 * sigma / bin_w)));
  if (half > 0 && sigma > 1e-9) {
    std::vector<double> kernel(static_cast<std::size_t>(2 * half + 1));
    for (int d = -half; d <= half; ++d) {
      const double z = d * bin_w / sigma;
      kernel[static_cast<std::size_t>(d + half)] = std::exp(-0.5 * z * z);
    }
    normalise(kernel);
    for (int i = 0; i < n; ++i) {
      double acc = 0.0;
      for (int d = -half; d <= half; ++d) {
        const int j = ((i - d) % n + n) % n;
        acc += kernel[static_cast<std::size_t>(d + half)] * post_[static_cast<std::size_t>(j)];
      }
      scratch_[static_cast<std::size_t>(i)] = acc;
    }
    post_.swap(scratch_);
  }
  const double a = 1.0 - std::exp(-cfg_.reset_rate_per_s * dt_s);
  for (double& x : post_) x = (1.0 - a) * x + a / n;
  normalise(post_);
}

FilteredHeading HeadingBayesFilter::update(TimeNs stamp, const std::array<double, kNumClasses>& p,
                                           double offset_rad, double weight) {
  const int n = static_cast<int>(post_.size());
  if (updates_ > 0) {
    const double dt = stamp > stamp_ ? to_seconds(stamp - stamp_) : 0.0;
    if (dt > cfg_.max_dt_s) {
      std::fill(post_.begin(), post_.end(), 1.0 / n);
    } else {
      predict(dt);
    }
  }
  if (updates_ == 0 || stamp > stamp_) stamp_ = stamp;
  ++updates_;
  const double w = std::clamp(weight, 0.0, 1.0);
  if (w > 0.0) {
    const double floor = cfg_.likelihood_floor;
    const double kappa = 1.0 / (cfg_.class_kernel_std_rad * cfg_.class_kernel_std_rad);
    for (int i = 0; i < n; ++i) {
      const double rho = wrap_angle(bin_centre(i, n) - offset_rad);
      const double l = floor + (1.0 - floor) * class_likelihood_at(p, rho, kappa);
      post_[static_cast<std::size_t>(i)] *= std::pow(std::max(l, 1e-12), w);
    }
    normalise(post_);
  }
  FilteredHeading out = estimate();
  out.stamp_ns = stamp;
  out.rel_heading_rad = wrap_angle(out.abs_heading_rad - offset_rad);
  return out;
}

FilteredHeading HeadingBayesFilter::estimate() const {
  const int n = static_cast<int>(post_.size());
  const auto mode = static_cast<int>(std::max_element(post_.begin(), post_.end()) - post_.begin());
  const double centre = bin_centre(mode, n);
  double sx = 0.0;
  double sy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a = bin_centre(i, n);
    if (angle_distance(a, centre) > cfg_.half_window_rad) continue;
    sx += post_[static_cast<std::size_t>(i)] * std::cos(a);
    sy += post_[static_cast<std::size_t>(i)] * std::sin(a);
  }
  FilteredHeading out;
  out.stamp_ns = stamp_;
  out.abs_heading_rad = (sx * sx + sy * sy) > 1e-18 ? wrap_angle(std::atan2(sy, sx)) : centre;
  double mass = 0.0;
  for (int i = 0; i < n; ++i) {
    if (angle_distance(bin_centre(i, n), out.abs_heading_rad) <= kConfidenceHalfRad) {
      mass += post_[static_cast<std::size_t>(i)];
    }
  }
  out.confidence = std::clamp(mass, 0.0, 1.0);
  return out;
}

FilteredHeading HeadingFilterBank::update(int id, TimeNs stamp, const HeadingPrediction& raw,
                                          double offset_rad, double weight) {
  auto it = filters_.find(id);
  if (it == filters_.end()) it = filters_.emplace(id, HeadingBayesFilter(cfg_)).first;
  FilteredHeading f = it->second.update(stamp, raw.probability, offset_rad, weight);
  if (cfg_.raw_gate_rad > 0.0 &&
      angle_distance(raw.rel_heading_rad, f.rel_heading_rad) <= cfg_.raw_gate_rad) {
    f.rel_heading_rad = wrap_angle(raw.rel_heading_rad);
    f.abs_heading_rad = wrap_angle(raw.rel_heading_rad + offset_rad);
    f.source = HeadingSource::kRaw;
  }
  return f;
}

void HeadingFilterBank::retain(const std::vector<int>& live_ids) {
  for (auto it = filters_.begin(); it != filters_.end();) {
    if (std::find(live_ids.begin(), live_ids.end(), it->first) == live_ids.end()) {
      it = filters_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace twinsight::heading
