#include "twinsight/foot/lowest_row.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace twinsight::foot {
namespace {

const cv::Scalar kGrass(40, 150, 45);       // Excess green 215, brightness 150.
const cv::Scalar kShadowGrass(20, 75, 22);  // Excess green 108: grass in a contact shadow.
const cv::Scalar kSole(35, 35, 35);         // Excess green 0.

// An ROI of grass with a little noise (seeded, sigma 2) and its robot mask.
struct Roi {
  cv::Mat bgr = cv::Mat(60, 100, CV_8UC3, kGrass);
  cv::Mat robot = cv::Mat::zeros(60, 100, CV_8U);
  void sole(int x0, int x1, int y0, int y1, bool in_mask = true) {
    cv::rectangle(bgr, cv::Point(x0, y0), cv::Point(x1, y1), kSole, cv::FILLED);
    if (in_mask)
      cv::rectangle(robot, cv::Point(x0, y0), cv::Point(x1, y1), cv::Scalar(255), cv::FILLED);
  }
  void noise() {
    cv::Mat n(bgr.size(), CV_16SC3);
    cv::theRNG().state = 3;
    cv::randn(n, 0, 2);
    cv::Mat f;
    bgr.convertTo(f, CV_16SC3);
    f += n;
    f.convertTo(bgr, CV_8UC3);
  }
};

TEST(LowestRow, ASoleRowTheMaskCallsGreenIsFound) {
  // The sole's last row (31) is a blur of sole and grass (excess green 60 of
  // the grass's 215: 72 % of the way to the sole); the mask stops at row 30.
  Roi r;
  r.sole(20, 60, 20, 30);
  cv::rectangle(r.bgr, cv::Point(20, 31), cv::Point(60, 31), cv::Scalar(40, 70, 40), cv::FILLED);
  r.noise();
  const LowestRow low = find_lowest_row(r.bgr, r.robot, {}, 30, 20, 60, LowestRowParams{});
  ASSERT_EQ(low.status, LowestRowStatus::kFound);
  EXPECT_EQ(low.row, 31);
  EXPECT_NEAR(low.u, 40.0, 0.5);
  EXPECT_EQ(low.pixels, 41);
  // At a stricter fraction (80 %) that row is grass.
  LowestRowParams strict;
  strict.sole_fraction = 0.8;
  EXPECT_EQ(find_lowest_row(r.bgr, r.robot, {}, 30, 20, 60, strict).row, 30);
}

TEST(LowestRow, ShadowedGrassUnderOneSoleIsNotTheLowestRow) {
  // Two soles; the right one (columns 60-80) reaches one row lower (31). Under
  // the left one, row 31 is shadowed grass that the mask took for robot
  // (desaturated, excess green 50 of the shadow's 108: 54 % of the way).
  Roi r;
  cv::rectangle(r.bgr, cv::Point(0, 31), cv::Point(99, 59), kShadowGrass, cv::FILLED);
  r.sole(20, 40, 20, 30);
  r.sole(60, 80, 20, 31);
  cv::rectangle(r.bgr, cv::Point(20, 31), cv::Point(40, 31), cv::Scalar(50, 75, 50), cv::FILLED);
  cv::rectangle(r.robot, cv::Point(20, 31), cv::Point(40, 31), cv::Scalar(255), cv::FILLED);
  r.noise();
  const LowestRow low = find_lowest_row(r.bgr, r.robot, {}, 31, 20, 80, LowestRowParams{});
  ASSERT_EQ(low.status, LowestRowStatus::kFound);
  EXPECT_EQ(low.row, 31);
  EXPECT_NEAR(low.u, 70.0, 0.5);  // The right sole only (the mask's pixels average to 50).
}

TEST(LowestRow, AWhiteLineUnderTheSoleIsNotSole) {
  // A white line (brightness 230, excess green 0, like a sole) runs under the
  // sole, rows 31-33: brighter than the grass, so not sole.
  Roi r;
  r.sole(20, 60, 20, 30);
  cv::rectangle(r.bgr, cv::Point(0, 31), cv::Point(99, 33), cv::Scalar(230, 230, 230), cv::FILLED);
  r.noise();
  const LowestRow low = find_lowest_row(r.bgr, r.robot, {}, 30, 20, 60, LowestRowParams{});
  ASSERT_EQ(low.status, LowestRowStatus::kFound);
  EXPECT_EQ(low.row, 30);
  EXPECT_NEAR(low.u, 40.0, 0.5);
  // Without the brightness test the line's row is taken.
  LowestRowParams no_margin;
  no_margin.line_margin = 255.0;
  const LowestRow line = find_lowest_row(r.bgr, r.robot, {}, 30, 20, 60, no_margin);
  EXPECT_EQ(line.row, 31);
  EXPECT_GT(line.pixels, 41);  // Beyond the sole's columns too.
}

TEST(LowestRow, HiddenPixelsAreNotLookedAt) {
  // The sole's last row lies inside a nearer robot's box: not this robot's.
  Roi r;
  r.sole(20, 60, 20, 30);
  cv::rectangle(r.bgr, cv::Point(20, 31), cv::Point(60, 31), kSole, cv::FILLED);
  cv::Mat hidden = cv::Mat::zeros(r.bgr.size(), CV_8U);
  cv::rectangle(hidden, cv::Point(0, 31), cv::Point(99, 59), cv::Scalar(1), cv::FILLED);
  const LowestRow low = find_lowest_row(r.bgr, r.robot, hidden, 30, 20, 60, LowestRowParams{});
  EXPECT_EQ(low.row, 30);
}

TEST(LowestRow, NoSoleLevelOrNoRoomIsSaid) {
  Roi r;
  r.sole(20, 60, 20, 30, /*in_mask=*/false);  // The mask has no robot above the window.
  EXPECT_EQ(find_lowest_row(r.bgr, r.robot, {}, 30, 20, 60, LowestRowParams{}).status,
            LowestRowStatus::kNoSole);
  Roi low_in_roi;
  low_in_roi.sole(20, 60, 40, 56);
  EXPECT_EQ(
      find_lowest_row(low_in_roi.bgr, low_in_roi.robot, {}, 56, 20, 60, LowestRowParams{}).status,
      LowestRowStatus::kOutOfWindow);  // Its grass rows would leave the ROI.
  EXPECT_EQ(find_lowest_row(r.bgr, r.robot, {}, 3, 20, 60, LowestRowParams{}).status,
            LowestRowStatus::kOutOfWindow);  // Its sole rows would.
  // Grass no greener than the sole (a grey floor): no contrast, nothing found.
  Roi grey;
  grey.bgr.setTo(cv::Scalar(90, 90, 90));
  grey.sole(20, 60, 20, 30);
  EXPECT_EQ(find_lowest_row(grey.bgr, grey.robot, {}, 30, 20, 60, LowestRowParams{}).status,
            LowestRowStatus::kNoSole);
}

}  // namespace
}  // namespace twinsight::foot
