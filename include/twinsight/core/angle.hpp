// Angle conventions (docs/heading_foot_geometry.md): radians, counter-clockwise positive,
// wrapped to (-pi, pi]. Pure functions; thread-compatible.
#pragma once
#include <cmath>
#include <numbers>

namespace twinsight {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  double r = std::fmod(a + kPi, kTwoPi);
  if (r <= 0.0) r += kTwoPi;
  return r - kPi;
}

/// Circular distance d(a, b) = |wrap(a - b)|, in [0, pi].
inline double angle_distance(double a, double b) { return std::abs(wrap_angle(a - b)); }

constexpr double deg_to_rad(double d) { return d * kPi / 180.0; }
constexpr double rad_to_deg(double r) { return r * 180.0 / kPi; }

}  // namespace twinsight
