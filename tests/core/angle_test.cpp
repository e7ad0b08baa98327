#include "twinsight/core/angle.hpp"

#include <gtest/gtest.h>

namespace twinsight {
namespace {

TEST(Angle, WrapIsInHalfOpenRange) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5 + kTwoPi * 5), 0.5, 1e-9);
  EXPECT_NEAR(wrap_angle(-0.5 - kTwoPi * 3), -0.5, 1e-9);
}

TEST(Angle, DistanceIsCircular) {
  EXPECT_NEAR(angle_distance(deg_to_rad(170), deg_to_rad(-170)), deg_to_rad(20), 1e-12);
  EXPECT_NEAR(angle_distance(0.0, kPi), kPi, 1e-12);
  EXPECT_NEAR(angle_distance(1.0, 1.0), 0.0, 1e-12);
}

}  // namespace
}  // namespace twinsight
