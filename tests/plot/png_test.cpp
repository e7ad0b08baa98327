#include "twinsight/plot/png.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "plot/test_util.hpp"
#include "twinsight/plot/xy_chart.hpp"

namespace twinsight::plot {
namespace {

TEST(Png, SavesAChartThatReadsBackIdentical) {
  testing::TempDir dir;
  XyChart c;
  c.series.push_back({"s", SeriesKind::kLine, {0, 1, 2}, {3, 1, 2}, palette(1), 2, 2});
  const cv::Mat img = render(c);
  const std::string path = dir.str() + "/chart.png";
  ASSERT_TRUE(save_png(img, path).is_ok());
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
}

TEST(Png, UnwritablePathIsAnIoErrorNamingIt) {
  const cv::Mat img(10, 10, CV_8UC3, kBackground);
  const Status s = save_png(img, "/nonexistent_dir_twinsight/x.png");
  EXPECT_EQ(s.code, StatusCode::kIoError);
  EXPECT_NE(s.message.find("/nonexistent_dir_twinsight/x.png"), std::string::npos);
  EXPECT_EQ(save_png(cv::Mat(), "/tmp/x.png").code, StatusCode::kInvalidInput);
}

TEST(Png, StacksPanels) {
  const cv::Mat a(10, 20, CV_8UC3, kBackground), b(5, 20, CV_8UC3, kInk);
  const cv::Mat s = stack_vertically({a, cv::Mat(), b});
  EXPECT_EQ(s.size(), cv::Size(20, 15));
  EXPECT_TRUE(stack_vertically({}).empty());
}

}  // namespace
}  // namespace twinsight::plot
