// The elementary axis rotations: right-handed, and each one orthonormal.
#include "twinsight/geometry/rotation.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <utility>

#include "twinsight/core/angle.hpp"

namespace twinsight::geometry {
namespace {

constexpr double kEps = 1e-12;

void expect_near(const cv::Vec3d& got, const cv::Vec3d& want) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], kEps) << "component " << i;
}

TEST(Rotation, QuarterTurnsAreRightHanded) {
  const double q = kPi / 2;
  expect_near(rot_x(q) * cv::Vec3d(0, 1, 0), {0, 0, 1});  // y -> z
  expect_near(rot_y(q) * cv::Vec3d(0, 0, 1), {1, 0, 0});  // z -> x
  expect_near(rot_z(q) * cv::Vec3d(1, 0, 0), {0, 1, 0});  // x -> y
}

TEST(Rotation, EachIsOrthonormalAndKeepsItsAxis) {
  for (const double a : {-2.5, -0.3, 0.0, 0.7, 3.0}) {
    for (const auto& [r, axis] :
         {std::pair{rot_x(a), cv::Vec3d(1, 0, 0)}, std::pair{rot_y(a), cv::Vec3d(0, 1, 0)},
          std::pair{rot_z(a), cv::Vec3d(0, 0, 1)}}) {
      const cv::Matx33d i = r * r.t();
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) EXPECT_NEAR(i(row, col), row == col ? 1.0 : 0.0, kEps);
      }
      EXPECT_NEAR(cv::determinant(r), 1.0, kEps);
      expect_near(r * axis, axis);
    }
  }
}

}  // namespace
}  // namespace twinsight::geometry
