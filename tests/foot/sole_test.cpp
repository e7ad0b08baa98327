#include "twinsight/foot/sole.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace twinsight::foot {
namespace {

const cv::Scalar kGrass(14, 157, 54);       // BGR; chroma 1.09, brightness 157.
const cv::Scalar kShadowGrass(7, 100, 32);  // The same grass darkened: chroma 1.15.
const cv::Scalar kSole(80, 76, 70);         // Grey: chroma 0.01, brightness 80 (0.51 of the grass).
const cv::Scalar kLine(220, 222, 220);      // White: chroma 0.01, brightness 222.
const cv::Scalar kLeg(230, 230, 230);

// An ROI of grass with seeded noise and its green mask (the grass pixels).
struct Roi {
  cv::Mat bgr = cv::Mat(80, 100, CV_8UC3, kGrass);
  cv::Mat green = cv::Mat(80, 100, CV_8U, cv::Scalar(255));
  void paint(int x0, int y0, int x1, int y1, const cv::Scalar& c, bool grass = false) {
    cv::rectangle(bgr, cv::Point(x0, y0), cv::Point(x1, y1), c, cv::FILLED);
    cv::rectangle(green, cv::Point(x0, y0), cv::Point(x1, y1), cv::Scalar(grass ? 255 : 0),
                  cv::FILLED);
  }
  // A robot's leg (white) on a sole (grey) whose lowest row is `bottom`.
  void foot(int x0, int x1, int bottom) {
    paint(x0 + 4, 0, x1 - 4, bottom - 6, kLeg);
    paint(x0, bottom - 5, x1, bottom, kSole);
  }
  void noise(double sigma = 3.0) {
    cv::Mat n(bgr.size(), CV_16SC3);
    cv::theRNG().state = 5;
    cv::randn(n, 0, sigma);
    cv::Mat f;
    bgr.convertTo(f, CV_16SC3);
    f += n;
    f.convertTo(bgr, CV_8UC3);
  }
  SoleRow find(const SoleParams& p = {}) const {
    const GrassLevel g = grass_level(bgr, green, {}, 1);
    return find_sole_row(bgr, {}, cv::Rect(0, 0, bgr.cols, bgr.rows), g, 100.0, p);
  }
};

TEST(Sole, ChromaIsHighForGrassAndNearZeroForGrey) {
  EXPECT_GT(chroma(cv::Vec3b(14, 157, 54)), 1.0);
  EXPECT_GT(chroma(cv::Vec3b(7, 100, 32)), 1.0);  // Shadowed grass keeps it.
  EXPECT_NEAR(chroma(cv::Vec3b(80, 76, 70)), 0.0, 0.05);
  EXPECT_NEAR(chroma(cv::Vec3b(0, 0, 0)), 0.0, 1e-12);
}

TEST(Sole, GrassLevelIsTheMeanOfTheGreenPixelsNotHidden) {
  Roi r;
  r.paint(0, 0, 49, 79, kSole);  // Left half robot, not green.
  cv::Mat hidden = cv::Mat::zeros(r.bgr.size(), CV_8U);
  hidden(cv::Rect(50, 0, 25, 80)).setTo(1);
  r.paint(50, 0, 74, 79, kLine, true);  // "Green" in the mask but hidden: not counted.
  const GrassLevel g = grass_level(r.bgr, r.green, hidden, 1);
  EXPECT_EQ(g.pixels, 25 * 80);
  EXPECT_NEAR(g.brightness, 157.0, 1e-9);
  EXPECT_NEAR(g.chroma, chroma(cv::Vec3b(14, 157, 54)), 1e-9);
}

TEST(Sole, TheLowestSoleRowIsFound) {
  Roi r;
  r.foot(20, 45, 50);
  r.foot(60, 85, 55);  // The nearer foot reaches lower.
  r.noise();
  const SoleRow s = r.find();
  ASSERT_EQ(s.status, SoleStatus::kFound);
  EXPECT_EQ(s.row, 55);
  EXPECT_NEAR(s.u, 72.5, 0.5);  // That foot's columns only.
}

TEST(Sole, AWhiteLineUnderTheSoleIsNotSole) {
  Roi r;
  r.paint(0, 60, 99, 64, kLine);
  r.foot(30, 60, 59);  // Standing on the line.
  r.noise();
  const SoleRow s = r.find();
  ASSERT_EQ(s.status, SoleStatus::kFound);
  EXPECT_EQ(s.row, 59);
}

TEST(Sole, ShadowedGrassUnderTheSoleIsNotSole) {
  Roi r;
  r.paint(15, 40, 75, 55, kShadowGrass, true);  // The robot's own shadow.
  r.foot(30, 60, 45);
  r.noise();
  const SoleRow s = r.find();
  ASSERT_EQ(s.status, SoleStatus::kFound);
  EXPECT_EQ(s.row, 45);
  // The same grass in low light (half as bright): the soles are darker too.
  Roi dim;
  dim.bgr = cv::Scalar(7, 78, 27);
  dim.paint(30, 40, 60, 45, cv::Scalar(40, 38, 35));
  dim.noise(2.0);
  EXPECT_EQ(dim.find().row, 45);
}

TEST(Sole, ThinDarkSpecksAreNotASole) {
  // A one-row dark streak (carpet wear, noise) below the real sole: a sole
  // is thick_fraction (2 %) of the box height, here 2 rows.
  Roi r;
  r.foot(30, 60, 40);
  r.paint(20, 60, 70, 60, kSole);
  const SoleRow s = r.find();
  ASSERT_EQ(s.status, SoleStatus::kFound);
  EXPECT_EQ(s.row, 40);
}

TEST(Sole, NoGrassOrNoSoleIsSaid) {
  Roi r;
  r.green = cv::Scalar(0);
  r.foot(30, 60, 40);
  EXPECT_EQ(r.find().status, SoleStatus::kNone);  // No grass level.
  Roi empty;
  empty.noise();
  EXPECT_EQ(empty.find().status, SoleStatus::kNone);
}

}  // namespace
}  // namespace twinsight::foot
