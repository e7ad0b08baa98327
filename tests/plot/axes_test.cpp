#include "twinsight/plot/axes.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace twinsight::plot {
namespace {

TEST(Axes, NiceStepIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(nice_step(1.0, 4), 0.5);  // 0.25 raw -> 0.5
  EXPECT_DOUBLE_EQ(nice_step(600.0, 6), 100.0);
  EXPECT_DOUBLE_EQ(nice_step(0.03, 6), 0.005);
  EXPECT_DOUBLE_EQ(nice_step(0.0, 6), 1.0);
  EXPECT_DOUBLE_EQ(nice_step(std::nan(""), 6), 1.0);
}

TEST(Axes, AutoRangeSkipsNanAndInfinityAndRoundsToTicks) {
  Axis a;
  const Range r = axis_range(a, {1.3, std::nan(""), 8.7, INFINITY, -INFINITY});
  EXPECT_DOUBLE_EQ(r.lo, 0.0);  // extent 1.3..8.7, step 2
  EXPECT_DOUBLE_EQ(r.hi, 10.0);
}

TEST(Axes, EmptyOrDegenerateDataGivesAUsableRange) {
  Axis a;
  const Range empty = axis_range(a, {});
  EXPECT_DOUBLE_EQ(empty.lo, 0.0);
  EXPECT_DOUBLE_EQ(empty.hi, 1.0);
  const Range nan_only = axis_range(a, {std::nan("")});
  EXPECT_LT(nan_only.lo, nan_only.hi);
  const Range one = axis_range(a, {4.0, 4.0});
  EXPECT_LT(one.lo, 4.0);
  EXPECT_GT(one.hi, 4.0);
}

TEST(Axes, ExplicitBoundsAndIncludeZeroWin) {
  Axis a;
  a.min = -2.0;
  a.max = 3.0;
  const Range r = axis_range(a, {10.0, 20.0});
  EXPECT_DOUBLE_EQ(r.lo, -2.0);
  EXPECT_DOUBLE_EQ(r.hi, 3.0);
  Axis z;
  z.include_zero = true;
  const Range rz = axis_range(z, {5.0, 7.0});
  EXPECT_DOUBLE_EQ(rz.lo, 0.0);
  EXPECT_GE(rz.hi, 7.0);
}

TEST(Axes, TicksAreInsideTheRange) {
  const std::vector<double> t = ticks_of({0.0, 10.0}, 5);
  ASSERT_EQ(t.size(), 6U);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 10.0);
  const std::vector<double> u = ticks_of({-0.13, 0.27}, 4);
  for (const double v : u) {
    EXPECT_GE(v, -0.13);
    EXPECT_LE(v, 0.27);
  }
  EXPECT_FALSE(u.empty());
}

TEST(Axes, TickTextHasTheDecimalsTheStepNeeds) {
  EXPECT_EQ(format_tick(10.0, 5.0), "10");
  EXPECT_EQ(format_tick(0.5, 0.5), "0.5");
  EXPECT_EQ(format_tick(0.25, 0.25), "0.25");
  EXPECT_EQ(format_tick(1.0, 0.2), "1.0");
}

TEST(Axes, FrameMapsDataToPixelsWithYUp) {
  Frame f;
  f.plot_px = cv::Rect(100, 50, 200, 100);
  f.x = {0.0, 10.0};
  f.y = {0.0, 1.0};
  EXPECT_EQ(f.to_px(0.0, 0.0), cv::Point(100, 150));
  EXPECT_EQ(f.to_px(10.0, 1.0), cv::Point(300, 50));
  EXPECT_TRUE(f.inside(5.0, 0.5));
  EXPECT_FALSE(f.inside(11.0, 0.5));
  EXPECT_FALSE(f.inside(std::nan(""), 0.5));
}

}  // namespace
}  // namespace twinsight::plot
