#include "twinsight/plot/histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plot/test_util.hpp"

namespace twinsight::plot {
namespace {

using testing::count_color;
const cv::Scalar kRed(0, 0, 230);

TEST(Histogram, BinsValuesAndSkipsNan) {
  const std::vector<Bin> b = bin_values({0.1, 0.2, 1.5, std::nan(""), 3.9}, 1.0);
  ASSERT_EQ(b.size(), 3U);
  EXPECT_DOUBLE_EQ(b[0].lo, 0.0);
  EXPECT_DOUBLE_EQ(b[0].count, 2.0);
  EXPECT_DOUBLE_EQ(b[1].lo, 1.0);
  EXPECT_DOUBLE_EQ(b[2].lo, 3.0);
  EXPECT_DOUBLE_EQ(b[2].hi, 4.0);
  EXPECT_TRUE(bin_values({1.0}, 0.0).empty());
}

TEST(Histogram, QuantileInterpolatesWithinTheBin) {
  const std::vector<Bin> b = {{0, 10, 50}, {10, 20, 50}};
  EXPECT_DOUBLE_EQ(bin_quantile(b, 0.5), 10.0);
  EXPECT_DOUBLE_EQ(bin_quantile(b, 0.25), 5.0);
  EXPECT_DOUBLE_EQ(bin_quantile(b, 0.99), 19.8);
  EXPECT_TRUE(std::isnan(bin_quantile({}, 0.5)));
  EXPECT_TRUE(std::isnan(bin_quantile({{0, 1, 0}}, 0.5)));
}

TEST(Histogram, BarsAreDrawnInTheirColourTallerForBiggerCounts) {
  HistogramChart h;
  h.color = kRed;
  h.x.min = 0;
  h.x.max = 2;
  h.bins = {{0, 1, 10}, {1, 2, 2}};
  const cv::Mat img = render(h);
  ASSERT_EQ(img.size(), cv::Size(900, 500));
  const int left = count_color(img, kRed, 40, cv::Rect(0, 0, img.cols / 2, img.rows));
  const int right = count_color(img, kRed, 40, cv::Rect(img.cols / 2, 0, img.cols / 2, img.rows));
  EXPECT_GT(left, 3 * right);
  EXPECT_GT(right, 0);
}

TEST(Histogram, EmptyAndInvalidBinsDrawNoBars) {
  HistogramChart h;
  h.color = kRed;
  h.bins = {{1, 1, 5}, {2, 3, std::nan("")}};
  const cv::Mat img = render(h);
  EXPECT_EQ(count_color(img, kRed, 40), 0);
  EXPECT_GT(count_color(img, kInk, 30), 300);
}

TEST(Histogram, MarkersAreDrawn) {
  HistogramChart h;
  h.bins = {{0, 1, 10}};
  h.markers = {{RefLineKind::kVertical, 0.5, "p50", kRed}};
  const cv::Mat img = render(h);
  EXPECT_GT(count_color(img, kRed, 40), 200);
}

}  // namespace
}  // namespace twinsight::plot
