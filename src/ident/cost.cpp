#include "twinsight/ident/cost.hpp"

#include <algorithm>
#include <cstddef>

#include "twinsight/core/angle.hpp"

namespace twinsight::ident {

double heading_gamma(const std::vector<double>& newest_headings_rad) {
  const std::size_t r = newest_headings_rad.size();
  if (r < 2) return 0.5;
  double min_d = kPi;
  for (std::size_t a = 0; a < r; ++a) {
    for (std::size_t b = a + 1; b < r; ++b) {
      min_d = std::min(min_d, angle_distance(newest_headings_rad[a], newest_headings_rad[b]));
    }
  }
  return std::clamp(static_cast<double>(r) / kTwoPi * min_d, 0.0, 1.0);
}

double mean_heading_error(const std::vector<HeadingPair>& pairs, bool weighted) {
  if (pairs.empty()) return 0.0;
  double sum = 0.0;
  double sum_w = 0.0;
  double sum_plain = 0.0;
  for (const auto& p : pairs) {
    const double d = angle_distance(p.seen_rad, p.broadcast_rad);
    const double w = std::max(p.weight, 0.0);
    sum += w * d;
    sum_w += w;
    sum_plain += d;
  }
  if (weighted && sum_w > 0.0) return sum / sum_w;
  return sum_plain / static_cast<double>(pairs.size());
}

double blended_cost(double heading_weight, double mean_error_rad, double position_distance_px,
                    double c_max_px) {
  // gamma/(pi D) sum d == gamma/pi * mean d.
  const double heading_term = heading_weight / kPi * mean_error_rad;
  const double position_ratio = std::clamp(position_distance_px / c_max_px, 0.0, 1.0);
  return heading_term + (1.0 - heading_weight) * position_ratio;
}

double identification_cost(const std::vector<HeadingPair>& pairs, double gamma,
                           double position_distance_px, double c_max_px, int tau_frames,
                           bool weighted) {
  const int d_i = static_cast<int>(pairs.size());
  if (d_i < tau_frames || d_i == 0) return kNoEvidenceCost;
  return blended_cost(gamma, mean_heading_error(pairs, weighted), position_distance_px, c_max_px);
}

}  // namespace twinsight::ident
