#include "twinsight/detect/hog.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace twinsight::detect {
namespace {

cv::Mat random_grey(int w, int h, std::uint64_t seed) {
  cv::Mat img(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  return img;
}

// Direct per-pixel computation, independent of the LUT and integral tables.
void direct_histogram(const cv::Mat& g, cv::Rect r, std::uint64_t out[kHogChannels]) {
  for (int c = 0; c < kHogChannels; ++c) out[c] = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int gx = g.at<std::uint8_t>(y, std::min(x + 1, g.cols - 1)) -
                     g.at<std::uint8_t>(y, std::max(x - 1, 0));
      const int gy = g.at<std::uint8_t>(std::min(y + 1, g.rows - 1), x) -
                     g.at<std::uint8_t>(std::max(y - 1, 0), x);
      double deg = std::atan2(static_cast<double>(gy), static_cast<double>(gx)) * 180.0 /
                   std::numbers::pi;
      if (deg < 0) deg += 180.0;
      if (deg >= 180.0) deg -= 180.0;
      const int bin = std::min(8, static_cast<int>(deg / 20.0));
      const auto mag = static_cast<std::uint64_t>(std::lround(std::hypot(gx, gy)));
      out[bin] += mag;
      out[kHogBins] += mag;
    }
  }
}

TEST(IntegralHogTest, RectangleHistogramEqualsDirectComputation) {
  const cv::Mat g = random_grey(97, 61, 42);  // odd size on purpose
  IntegralHog ih;
  ih.compute(g);
  ASSERT_EQ(ih.width(), 97);
  ASSERT_EQ(ih.height(), 61);
  cv::RNG rng(7);
  for (int t = 0; t < 300; ++t) {
    const int x = rng.uniform(0, g.cols);
    const int y = rng.uniform(0, g.rows);
    const int w = rng.uniform(1, g.cols - x + 1);
    const int h = rng.uniform(1, g.rows - y + 1);
    std::uint64_t direct[kHogChannels];
    direct_histogram(g, {x, y, w, h}, direct);
    for (int c = 0; c < kHogChannels; ++c) {
      ASSERT_EQ(ih.rect_sum(x, y, w, h, c), direct[c]) << "rect " << x << "," << y << "," << w
                                                         << "," << h << " channel " << c;
    }
  }
}

TEST(IntegralHogTest, EmptyImageGivesEmptyTable) {
  IntegralHog ih;
  ih.compute(cv::Mat());
  EXPECT_EQ(ih.width(), 0);
  EXPECT_EQ(ih.height(), 0);
}

TEST(IntegralHogTest, GradientBinsFollowOrientation) {
  int bin = 0;
  int mag = 0;
  gradient_bin(10, 0, bin, mag);  // 0 deg
  EXPECT_EQ(bin, 0);
  EXPECT_EQ(mag, 10);
  gradient_bin(0, 10, bin, mag);  // 90 deg
  EXPECT_EQ(bin, 4);
  gradient_bin(-10, 0, bin, mag);  // 180 deg == 0 (unsigned)
  EXPECT_EQ(bin, 0);
  gradient_bin(-10, -1, bin, mag);  // ~5.7 deg after folding
  EXPECT_EQ(bin, 0);
  gradient_bin(-10, 1, bin, mag);  // ~174 deg
  EXPECT_EQ(bin, 8);
}

TEST(BlockFeatureTest, MatchesDirectCellSumsAndIsNormalised) {
  const cv::Mat g = random_grey(40, 70, 3);
  IntegralHog ih;
  ih.compute(g);
  const Block b{4, 8, 16, 24};
  const ScaledBlock sb = scale_block(b, 1.0, ih.row_stride());
  float v[kBlockDims];
  block_feature(ih.at(2, 3), sb, v);
  std::uint64_t block[kHogChannels];
  direct_histogram(g, {2 + 4, 3 + 8, 16, 24}, block);
  double sum_sq = 0.0;
  for (int cell = 0; cell < 4; ++cell) {
    std::uint64_t h[kHogChannels];
    direct_histogram(g, {6 + (cell & 1) * 8, 11 + (cell >> 1) * 12, 8, 12}, h);
    for (int k = 0; k < kHogBins; ++k) {
      const double expect = std::sqrt(static_cast<double>(h[k]) / (block[kHogBins] + kHogEps));
      EXPECT_NEAR(v[cell * kHogBins + k], expect, 1e-5);
      sum_sq += v[cell * kHogBins + k] * v[cell * kHogBins + k];
    }
  }
  EXPECT_NEAR(sum_sq, 1.0, 1e-3);  // L1-sqrt: squares sum to total / (total + eps)
}

TEST(BlockPoolTest, VariedSizesAndAspectsInsideWindow) {
  const auto pool = make_block_pool(32, 64);
  ASSERT_GT(pool.size(), 200U);
  bool square = false, tall = false, wide = false;
  int min_w = 1000, max_h = 0;
  for (const Block& b : pool) {
    EXPECT_GE(b.x, 0);
    EXPECT_GE(b.y, 0);
    EXPECT_LE(b.x + b.w, 32);
    EXPECT_LE(b.y + b.h, 64);
    EXPECT_EQ(b.w % 2, 0);
    EXPECT_EQ(b.h % 2, 0);
    square |= b.w == b.h;
    tall |= b.h == 2 * b.w;
    wide |= b.w == 2 * b.h;
    min_w = std::min(min_w, b.w);
    max_h = std::max(max_h, b.h);
  }
  EXPECT_TRUE(square && tall && wide);
  EXPECT_EQ(min_w, 8);
  EXPECT_EQ(max_h, 64);
}

}  // namespace
}  // namespace twinsight::detect
