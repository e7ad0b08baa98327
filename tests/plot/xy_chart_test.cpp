#include "twinsight/plot/xy_chart.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plot/test_util.hpp"

namespace twinsight::plot {
namespace {

using testing::count_color;
const cv::Scalar kRed(0, 0, 230);

XyChart chart_0_10() {
  XyChart c;
  c.title = "test";
  c.x.label = "x (m)";
  c.y.label = "y (deg)";
  c.x.min = 0;
  c.x.max = 10;
  c.y.min = 0;
  c.y.max = 10;
  return c;
}

TEST(XyChart, RendersAtTheRequestedSize) {
  XyChart c = chart_0_10();
  c.width_px = 640;
  c.height_px = 360;
  const cv::Mat img = render(c);
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 360);
  EXPECT_EQ(img.type(), CV_8UC3);
}

TEST(XyChart, EmptyChartDrawsAxesButNoSeries) {
  XyChart c;  // no series, auto ranges
  const cv::Mat img = render(c);
  ASSERT_FALSE(img.empty());
  EXPECT_GT(count_color(img, kInk, 30), 500);  // frame, ticks, "no data"
  EXPECT_EQ(count_color(img, kRed, 40), 0);
}

TEST(XyChart, ScatterPointsLandWhereTheirValuesAre) {
  XyChart c = chart_0_10();
  c.series.push_back({"", SeriesKind::kScatter, {9.0}, {9.0}, kRed, 2, 4});
  const cv::Mat img = render(c);
  const cv::Rect top_right(img.cols / 2, 0, img.cols / 2, img.rows / 2);
  const cv::Rect bottom_left(0, img.rows / 2, img.cols / 2, img.rows / 2);
  EXPECT_GT(count_color(img, kRed, 40, top_right), 20);
  EXPECT_EQ(count_color(img, kRed, 40, bottom_left), 0);
}

TEST(XyChart, LineCoversTheColumnsItSpans) {
  XyChart c = chart_0_10();
  c.series.push_back({"line", SeriesKind::kLine, {0.0, 10.0}, {5.0, 5.0}, kRed, 2, 2});
  const cv::Mat img = render(c);
  // Columns across the middle of the image each hold red (the line), the legend aside.
  int columns_with_red = 0;
  for (int x = img.cols / 4; x < 3 * img.cols / 4; ++x) {
    if (count_color(img, kRed, 40, cv::Rect(x, img.rows / 4, 1, img.rows / 2)) > 0) {
      ++columns_with_red;
    }
  }
  EXPECT_EQ(columns_with_red, img.cols / 2);
}

TEST(XyChart, NanPointsAreSkippedAndBreakTheLine) {
  XyChart c = chart_0_10();
  c.series.push_back(
      {"", SeriesKind::kLine, {0.0, 5.0, 10.0}, {1.0, std::nan(""), 9.0}, kRed, 2, 2});
  const cv::Mat img = render(c);
  EXPECT_EQ(count_color(img, kRed, 40), 0);  // no two finite neighbours: nothing drawn
  c.series[0].kind = SeriesKind::kLineWithDots;
  const cv::Mat dots = render(c);
  EXPECT_GT(count_color(dots, kRed, 40), 0);  // the two finite points as dots
  const cv::Rect middle(dots.cols * 2 / 5, dots.rows / 3, dots.cols / 5, dots.rows / 3);
  EXPECT_EQ(count_color(dots, kRed, 40, middle), 0);
}

TEST(XyChart, AutoRangeIgnoresNanAndKeepsAllFinitePointsVisible) {
  XyChart c;
  c.series.push_back({"",
                      SeriesKind::kScatter,
                      {1.0, 2.0, 3.0, std::nan("")},
                      {100.0, std::nan(""), 300.0, 5000.0},
                      kRed,
                      2,
                      3});
  const cv::Mat img = render(c);
  EXPECT_GT(count_color(img, kRed, 40), 20);
}

TEST(XyChart, ReferenceLinesAreDrawn) {
  XyChart c = chart_0_10();
  c.lines.push_back({RefLineKind::kHorizontal, 8.0, "limit", kRed});
  const cv::Mat img = render(c);
  EXPECT_GT(count_color(img, kRed, 40), 300);
}

TEST(XyChart, DrawsIntoAPanelOnly) {
  cv::Mat img(400, 400, CV_8UC3, cv::Scalar(0, 0, 0));
  XyChart c = chart_0_10();
  draw(c, img, cv::Rect(0, 0, 400, 200));
  EXPECT_EQ(cv::countNonZero(img(cv::Rect(0, 200, 400, 200)).reshape(1)), 0);
  EXPECT_GT(count_color(img, kBackground, 0, cv::Rect(0, 0, 400, 200)), 10000);
}

}  // namespace
}  // namespace twinsight::plot
