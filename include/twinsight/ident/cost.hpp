// The paper's formulas of identification (docs/identification.md, "Formulas as
// implemented"): gamma, the mean heading error and the cost G.
//
// Pure functions of their arguments (thread-compatible, no state).
#pragma once
#include <vector>

namespace twinsight::ident {

/// G for a pair without enough evidence (D_i < tau), as in the paper. Pairs with
/// a cost >= this value are never labelled.
constexpr double kNoEvidenceCost = 2.0;

/// One (seen, broadcast) heading pair of a buffer slot: T_rot[k], R_rot[k].
struct HeadingPair {
  double seen_rad = 0.0;
  double broadcast_rad = 0.0;
  double weight = 1.0;  ///< Heading confidence; used only when weighted.
};

/// gamma = r/(2 pi) * min_{a<b} d(psi_a, psi_b) if r >= 2 else 0.5, clamped to [0, 1];
/// `newest_headings_rad` holds R_rot^a[1] of the r broadcasting robots.
double heading_gamma(const std::vector<double>& newest_headings_rad);

/// Mean circular error of `pairs` (weighted by `weight` when `weighted` and the
/// weights sum to > 0), rad in [0, pi]; 0 for no pairs.
double mean_heading_error(const std::vector<HeadingPair>& pairs, bool weighted);

/// The blend of the two terms of G: heading_weight / pi * mean_error_rad +
/// (1 - heading_weight) * min(position_distance_px / c_max_px, 1) (ratio clamped to [0, 1]).
/// The paper's G with heading_weight = gamma; the long-term evidence's G with
/// max(gamma, min_heading_weight).
double blended_cost(double heading_weight, double mean_error_rad, double position_distance_px,
                    double c_max_px);

/// The paper's G_ij: gamma/(pi D) sum_k d(T_rot[k], R_rot[k]) + (1-gamma)/C_max *
/// position_distance_px if D = pairs.size() >= tau_frames, else kNoEvidenceCost.
/// `weighted` replaces the plain mean by the weighted mean (improvement).
/// The position ratio is clamped to [0, 1].
double identification_cost(const std::vector<HeadingPair>& pairs, double gamma,
                           double position_distance_px, double c_max_px, int tau_frames,
                           bool weighted = false);

}  // namespace twinsight::ident
