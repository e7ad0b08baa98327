#include "twinsight/plot/timeline.hpp"

#include <gtest/gtest.h>

#include "plot/test_util.hpp"

namespace twinsight::plot {
namespace {

using testing::count_color;
const cv::Scalar kGreen(0, 200, 0), kRed(0, 0, 230);

TEST(Timeline, SegmentsAreRunsOfEqualCategoryAndValue) {
  TimelineRow r;
  r.category = {0, 0, 1, 1, 1, -1, 0};
  r.value = {1, 1, 2, 2, 3};
  const std::vector<Segment> s = segments_of(r);
  ASSERT_EQ(s.size(), 5U);
  EXPECT_EQ(s[0].begin, 0);
  EXPECT_EQ(s[0].end, 2);
  EXPECT_EQ(s[1].value, 2);
  EXPECT_EQ(s[2].value, 3);
  EXPECT_EQ(s[3].category, -1);
  EXPECT_EQ(s[4].begin, 6);
  EXPECT_EQ(s[4].value, -1);
  EXPECT_TRUE(segments_of(TimelineRow{}).empty());
}

TEST(Timeline, RowsAreDrawnTopToBottomInTheirCategoryColours) {
  TimelineChart c;
  c.categories = {{"right", kGreen}, {"wrong", kRed}};
  TimelineRow a{"robot 1", std::vector<int>(100, 0), {}};
  TimelineRow b{"robot 2", std::vector<int>(100, -1), {}};
  for (int i = 50; i < 100; ++i) b.category[static_cast<std::size_t>(i)] = 1;
  c.rows = {a, b};
  const cv::Mat img = render(c);
  ASSERT_EQ(img.size(), cv::Size(900, 500));
  const cv::Rect top(0, 60, img.cols, (img.rows - 60) / 2 - 20);
  const cv::Rect bottom(0, img.rows / 2 + 40, img.cols, img.rows / 2 - 100);
  EXPECT_GT(count_color(img, kGreen, 40, top), 10000);
  EXPECT_EQ(count_color(img, kGreen, 40, bottom), 0);
  // Robot 2 is wrong only in its second half.
  const cv::Rect bottom_left(0, bottom.y, img.cols / 2 - 20, bottom.height);
  const cv::Rect bottom_right(img.cols / 2 + 60, bottom.y, img.cols / 2 - 80, bottom.height);
  EXPECT_EQ(count_color(img, kRed, 40, bottom_left), 0);
  EXPECT_GT(count_color(img, kRed, 40, bottom_right), 5000);
}

TEST(Timeline, EmptyChartRenders) {
  TimelineChart c;
  const cv::Mat img = render(c);
  EXPECT_EQ(img.size(), cv::Size(900, 500));
  EXPECT_GT(count_color(img, kInk, 30), 300);
  TimelineChart unknown;
  unknown.rows = {{"r", {5, 7, -3}, {}}};  // categories out of range: nothing drawn, no crash
  const cv::Mat img2 = render(unknown);
  EXPECT_EQ(img2.size(), cv::Size(900, 500));
}

}  // namespace
}  // namespace twinsight::plot
