// Elementary rotations about the coordinate axes (right-handed, angle in radians, positive
// counter-clockwise looking down the axis towards the origin). Pure functions; thread-safe.
#pragma once
#include <cmath>
#include <opencv2/core/matx.hpp>

namespace twinsight::geometry {

/// Rotation by `a` rad about x.
inline cv::Matx33d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
/// Rotation by `a` rad about y.
inline cv::Matx33d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}
/// Rotation by `a` rad about z.
inline cv::Matx33d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

}  // namespace twinsight::geometry
