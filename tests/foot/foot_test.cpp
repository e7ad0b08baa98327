#include "twinsight/foot/foot.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace twinsight::foot {
namespace {

// Seeded camera noise: randn into 8 bits (negative draws clip to 0), added.
void add_noise(cv::Mat& img, std::uint32_t seed, double sigma) {
  cv::Mat noise(img.size(), CV_8UC3);
  cv::theRNG().state = seed;
  cv::randn(noise, 0, sigma);
  img += noise;
}

// Field green with noise; a dark robot-like blob (body + two legs) whose
// lowest pixel row is `bottom_v`.
cv::Mat field(cv::Scalar green = cv::Scalar(40, 150, 45), std::uint32_t seed = 1) {
  cv::Mat img(480, 640, CV_8UC3, green);
  add_noise(img, seed, 8);
  return img;
}

void draw_robot(cv::Mat& img, int cx, int top_v, int bottom_v) {
  const int h = bottom_v - top_v;
  cv::rectangle(img, cv::Point(cx - 20, top_v), cv::Point(cx + 20, top_v + h / 2),
                cv::Scalar(60, 60, 60), cv::FILLED);
  cv::rectangle(img, cv::Point(cx - 16, top_v + h / 2), cv::Point(cx - 6, bottom_v),
                cv::Scalar(30, 30, 30), cv::FILLED);
  cv::rectangle(img, cv::Point(cx + 6, top_v + h / 2), cv::Point(cx + 16, bottom_v),
                cv::Scalar(220, 220, 220), cv::FILLED);
  // Both legs end in dark soles, as the real robot's do.
  cv::rectangle(img, cv::Point(cx + 6, bottom_v - 3), cv::Point(cx + 16, bottom_v),
                cv::Scalar(30, 30, 30), cv::FILLED);
}

// The robot of draw_robot on both soles as one dark bar, rows 325-330
// (columns 298-342): its foot is (320, 330).
cv::Mat robot_on_soles() {
  cv::Mat img = field();
  draw_robot(img, 320, 200, 324);
  cv::rectangle(img, cv::Point(298, 325), cv::Point(342, 330), cv::Scalar(35, 35, 35), cv::FILLED);
  return img;
}

// The mask scan alone (sole_lowest_row off): the tests of its rules draw
// dark legs, which the sole rule would take for soles.
FootConfig mask_scan() {
  FootConfig c;
  c.sole_lowest_row = false;
  return c;
}

// A fresh detector with `cfg` that observes `img` once, then refines `obs`
// (with the frame's other boxes): for the "what the old rule did" checks.
FootStatus refine_fresh(const FootConfig& cfg, const cv::Mat& img, Observation& obs,
                        const std::vector<cv::Rect2f>& others = {}) {
  FootDetector det(cfg);
  det.observe_frame(img);
  return det.refine(img, obs, others);
}

// det, on a robot whose soles end on row 330 around column 320 (its box at (296, 196),
// 48 x 140 px), finds the foot there: row 330, column 320 +- x_tol_px.
void expect_foot_on_soles(FootDetector& det, const cv::Mat& img, Observation& obs,
                          float x_tol_px) {
  obs.box = cv::Rect2f(296, 196, 48, 140);
  det.observe_frame(img);
  ASSERT_EQ(det.refine(img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 330.0F, 1.5F);
  EXPECT_NEAR(obs.foot_px.x, 320.0F, x_tol_px);
}

TEST(Foot, FindsLowestNonGreenRowWhenBoxBottomIsOff) {
  FootDetector det;
  for (const int offset : {-12, -6, 0, 8, 15}) {
    cv::Mat img = field();
    draw_robot(img, 320, 200, 330);
    EXPECT_EQ(det.observe_frame(img), FieldColourState::kReliable);
    Observation obs;
    obs.box = cv::Rect2f(296, 196, 48, static_cast<float>(330 - 196 + offset));
    ASSERT_EQ(det.refine(img, obs), FootStatus::kSegmented) << offset;
    EXPECT_NEAR(obs.foot_px.y, 330.0F, 1.5F) << "box bottom offset " << offset;
    EXPECT_NEAR(obs.foot_px.x, 320.0F, 6.0F);
  }
}

TEST(Foot, IgnoresFieldLineBelowTheRobot) {
  FootDetector det;
  cv::Mat img = field();
  cv::rectangle(img, cv::Point(0, 345), cv::Point(639, 350), cv::Scalar(235, 235, 235), cv::FILLED);
  draw_robot(img, 320, 200, 330);
  det.observe_frame(img);
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 140);
  ASSERT_EQ(det.refine(img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 330.0F, 1.5F);
}

TEST(Foot, NearerRobotBelowIsMaskedWithTheOtherBoxes) {
  FootDetector det(mask_scan());
  cv::Mat img = field();
  draw_robot(img, 320, 200, 330);  // Far robot.
  draw_robot(img, 335, 300, 440);  // Nearer robot, its body just below the far one's feet.
  det.observe_frame(img);
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 134);
  const std::vector<cv::Rect2f> boxes = {obs.box, cv::Rect2f(311, 296, 48, 144)};
  // Without the other boxes no foot of this robot is found: the nearer
  // robot's body runs on to the ROI's border (a line, to the scan), and what
  // is left ends at v 299, too far above the box bottom to be a foot.
  EXPECT_EQ(det.refine(img, obs), FootStatus::kBoxBottom);
  ASSERT_EQ(det.refine(img, obs, boxes), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 330.0F, 1.5F);  // Its left leg shows beside the near box.
}

// Two robots side by side at about the same depth, boxes overlapping. A's
// feet are in truth 3 rows lower than B's, but A's (noisy) box bottom is 4 px
// higher than B's. With a 2 px margin B's box hid A's right leg and A's foot
// came out on its left leg alone.
TEST(Foot, RobotsSideBySideDoNotHideEachOther) {
  cv::Mat img = field();
  draw_robot(img, 320, 200, 334);  // A.
  draw_robot(img, 350, 197, 331);  // B.
  const cv::Rect2f a(296, 196, 48, 134), b(326, 196, 48, 138);
  const std::vector<cv::Rect2f> boxes = {a, b};
  Observation obs;
  obs.box = a;
  FootDetector det(mask_scan());
  det.observe_frame(img);
  ASSERT_EQ(det.refine(img, obs, boxes), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 334.0F, 1.0F);
  EXPECT_NEAR(obs.foot_px.x, 320.0F, 3.0F);  // The mean of A's two legs.
  FootConfig two_px = mask_scan();
  two_px.nearer_margin_fraction = 2.0 / 134.0;
  ASSERT_EQ(refine_fresh(two_px, img, obs, boxes), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 334.0F, 1.0F);
  EXPECT_LT(obs.foot_px.x, 312.0F);
}

// A far robot whose legs a nearer robot hides: with the nearer box masked,
// all that is left in the far robot's ROI is its hanging arm, ending 40 px
// above its box bottom. That is no foot: the box bottom, flagged.
TEST(Foot, ARowFarAboveTheBoxBottomFallsBackToIt) {
  cv::Mat img = field();
  draw_robot(img, 320, 200, 330);  // Far robot.
  cv::rectangle(img, cv::Point(297, 200), cv::Point(302, 290), cv::Scalar(60, 60, 60),
                cv::FILLED);       // Its arm.
  draw_robot(img, 324, 280, 440);  // Nearer robot in front of its legs.
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 134);
  const std::vector<cv::Rect2f> boxes = {obs.box, cv::Rect2f(304, 276, 40, 168)};
  FootDetector det;
  det.observe_frame(img);
  EXPECT_EQ(det.refine(img, obs, boxes), FootStatus::kBoxBottom);
  EXPECT_FLOAT_EQ(obs.foot_px.x, 320.0F);
  EXPECT_FLOAT_EQ(obs.foot_px.y, 330.0F);
  FootConfig off;
  off.max_rise_fraction = 1.0;
  ASSERT_EQ(refine_fresh(off, img, obs, boxes), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 290.0F, 1.5F);  // The arm's lower end.
}

TEST(Foot, ShinsBelowAGreenKneeGapStillCount) {
  // A standing robot: thighs and shins drawn apart with a 5 px green gap at
  // the knee, inside the scanned region. Before knee_gap_fraction only the
  // component reaching the region's top (the thighs) counted and the foot
  // came out at the knee (v 287), 43 px too high.
  FootDetector det(mask_scan());
  cv::Mat img = field();
  const cv::Scalar white(220, 220, 220);
  cv::rectangle(img, cv::Point(300, 200), cv::Point(340, 265), white, cv::FILLED);   // Body.
  cv::rectangle(img, cv::Point(304, 265), cv::Point(314, 287), white, cv::FILLED);   // Thighs.
  cv::rectangle(img, cv::Point(326, 265), cv::Point(336, 287), white, cv::FILLED);
  cv::rectangle(img, cv::Point(304, 293), cv::Point(314, 322), white, cv::FILLED);   // Shins.
  cv::rectangle(img, cv::Point(326, 293), cv::Point(336, 322), white, cv::FILLED);
  cv::rectangle(img, cv::Point(300, 322), cv::Point(318, 330), cv::Scalar(30, 30, 30),
                cv::FILLED);  // Soles.
  cv::rectangle(img, cv::Point(322, 322), cv::Point(340, 330), cv::Scalar(30, 30, 30),
                cv::FILLED);
  det.observe_frame(img);
  Observation obs;
  obs.box = cv::Rect2f(300, 200, 41, 131);
  ASSERT_EQ(det.refine(img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 330.0F, 1.5F);
  EXPECT_NEAR(obs.foot_px.x, 320.0F, 3.0F);

  FootConfig no_gap = mask_scan();
  no_gap.knee_gap_fraction = 0.0;  // Gap 2 px at most: the shins are lost again.
  // The knee, 44 px above the box bottom, is too high for a foot.
  EXPECT_EQ(refine_fresh(no_gap, img, obs), FootStatus::kBoxBottom);
  no_gap.max_rise_fraction = 1.0;
  ASSERT_EQ(refine_fresh(no_gap, img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 287.0F, 1.5F);
}

// Two soles side by side (a dark bar) and a white field mark, narrower than a
// robot row, touching the left sole from below and going on 20 rows down.
TEST(Foot, FieldMarkUnderTheSoleIsNotTheFoot) {
  cv::Mat img = robot_on_soles();
  cv::rectangle(img, cv::Point(302, 331), cv::Point(307, 350), cv::Scalar(235, 235, 235),
                cv::FILLED);
  Observation obs;
  FootDetector det(mask_scan());
  ASSERT_NO_FATAL_FAILURE(expect_foot_on_soles(det, img, obs, 3.0F));
  FootConfig off = mask_scan();
  off.mark_tail_fraction = 0.0;  // Followed into the mark: lower and to the left.
  ASSERT_EQ(refine_fresh(off, img, obs), FootStatus::kSegmented);
  EXPECT_GT(obs.foot_px.y, 332.0F);
  EXPECT_LT(obs.foot_px.x, 310.0F);
  // A short tip (3 rows) below the sole is still followed.
  cv::Mat tip = robot_on_soles();
  cv::rectangle(tip, cv::Point(330, 331), cv::Point(341, 333), cv::Scalar(35, 35, 35), cv::FILLED);
  det.observe_frame(tip);
  ASSERT_EQ(det.refine(tip, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 333.0F, 1.0F);
}

// Clutter beside the robot: an L-shaped object that comes into the ROI in the
// side margin just below the feet (within the knee gap of the legs' bounding
// box) and reaches under the box 20 rows below the soles.
TEST(Foot, ClutterBesideTheFeetIsNotLinkedAcrossTheKneeGap) {
  cv::Mat img = field();
  draw_robot(img, 320, 200, 330);
  const cv::Scalar white(235, 235, 235);
  cv::rectangle(img, cv::Point(289, 334), cv::Point(293, 365), white, cv::FILLED);
  cv::rectangle(img, cv::Point(289, 350), cv::Point(330, 365), white, cv::FILLED);
  Observation obs;
  FootDetector det(mask_scan());
  ASSERT_NO_FATAL_FAILURE(expect_foot_on_soles(det, img, obs, 6.0F));
  FootConfig bbox_link = mask_scan();
  bbox_link.knee_link_below = false;  // Linked by its bounding box: the foot in the clutter.
  ASSERT_EQ(refine_fresh(bbox_link, img, obs), FootStatus::kSegmented);
  EXPECT_GT(obs.foot_px.y, 355.0F);
}

// The soles' lower edge blurred over the grass: the left sole ends in a solid
// row (v 326), the right one a row lower in a row that is 85 % sole and 15 %
// grass (v 327), as the optics blur leaves the lowest row of a sole whose
// edge lies just below the pixel centres. Such a pixel keeps the grass's hue
// and S ~ 92 against the grass's 187: with the saturation floor at 0.35 of
// the median S (65) it was mostly green, the foot came out at v 326 between
// the soles or on a few noisy pixels of the blend row; at 0.55 (103) the blend
// row is robot.
TEST(Foot, BlendedLowerEdgeOfADarkSoleIsRobot) {
  const cv::Vec3d grass(45, 150, 40), sole(30, 33, 35);  // BGR.
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(grass[0], grass[1], grass[2]));
  draw_robot(img, 320, 200, 318);
  const cv::Scalar dark(sole[0], sole[1], sole[2]);
  cv::rectangle(img, cv::Point(298, 318), cv::Point(318, 326), dark, cv::FILLED);
  cv::rectangle(img, cv::Point(322, 318), cv::Point(342, 326), dark, cv::FILLED);
  const cv::Vec3d blend = 0.85 * sole + 0.15 * grass;
  cv::rectangle(img, cv::Point(322, 327), cv::Point(342, 327),
                cv::Scalar(blend[0], blend[1], blend[2]), cv::FILLED);
  add_noise(img, 7, 3);
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 132);
  FootDetector det;
  det.observe_frame(img);
  ASSERT_EQ(det.refine(img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 327.0F, 0.5F);
  EXPECT_NEAR(obs.foot_px.x, 332.0F, 3.0F);
  // The blend row (21 pixels) in the field mask: robot now, mostly green before.
  const auto robot_in_blend_row = [&](const FootDetector& d) {
    cv::Mat green;
    d.green_mask(img(cv::Rect(322, 327, 21, 1)), green);
    return 21 - cv::countNonZero(green);
  };
  EXPECT_GE(robot_in_blend_row(det), 17);
  FootConfig low;
  low.auto_sat_fraction = 0.35;  // Before.
  FootDetector old(low);
  old.observe_frame(img);
  EXPECT_LE(robot_in_blend_row(old), 6);
}

// Both soles as one dark bar (rows 325-330) and a thin white field line
// coming in from the left that touches the soles' corner from below (2 rows:
// the opening erases it, the rows followed in the raw mask do not).
TEST(Foot, FieldLineRunningOnBeyondTheSoleIsNotFollowed) {
  cv::Mat img = robot_on_soles();
  cv::rectangle(img, cv::Point(0, 331), cv::Point(297, 332), cv::Scalar(235, 235, 235), cv::FILLED);
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 140);
  ASSERT_EQ(refine_fresh(mask_scan(), img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 330.0F, 1.0F);
  EXPECT_NEAR(obs.foot_px.x, 320.0F, 3.0F);
  FootConfig off = mask_scan();
  off.follow_overhang_fraction = -1.0;  // Followed into the line: lower, and to the left.
  off.exg_lowest_row = false;           // (Which excess green would undo: the line is bright.)
  ASSERT_EQ(refine_fresh(off, img, obs), FootStatus::kSegmented);
  EXPECT_GT(obs.foot_px.y, 331.5F);
  EXPECT_LT(obs.foot_px.x, 300.0F);
}

// The same line, 4 rows thick (it survives the opening and joins the soles'
// component), reaching the ROI's left border: its pixels are not the robot's.
// The robot stands on it (drawn over it).
TEST(Foot, FieldLineFromTheRoiBorderIsNotTheRobotRow) {
  cv::Mat img = field();
  cv::rectangle(img, cv::Point(0, 328), cv::Point(320, 331), cv::Scalar(235, 235, 235), cv::FILLED);
  draw_robot(img, 320, 200, 324);
  cv::rectangle(img, cv::Point(298, 325), cv::Point(342, 330), cv::Scalar(35, 35, 35), cv::FILLED);
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 140);
  FootDetector det(mask_scan());
  det.observe_frame(img);
  ASSERT_EQ(det.refine(img, obs), FootStatus::kSegmented);
  // The sole's rows joined to the line go with it: the foot is the sole's
  // last row alone, a little high but on the robot's axis.
  EXPECT_NEAR(obs.foot_px.y, 330.0F, 4.0F);
  EXPECT_NEAR(obs.foot_px.x, 320.0F, 3.0F);
  FootConfig off = mask_scan();
  off.border_run_is_line = false;  // The line's lowest row, inside the box, taken for the feet.
  off.exg_lowest_row = false;      // (Which excess green would undo: the line is bright.)
  ASSERT_EQ(refine_fresh(off, img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 331.0F, 1.0F);
  EXPECT_LT(obs.foot_px.x, 312.0F);
  // Where the image clips the ROI (the robot at the image's left edge), a
  // run reaching the border may be the robot's own: it counts.
  cv::Mat edge = img.colRange(291, img.cols).clone();
  obs.box = cv::Rect2f(5, 196, 48, 140);
  det.observe_frame(edge);
  ASSERT_EQ(det.refine(edge, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 331.0F, 1.0F);
}

// Two soles in a contact shadow; the right one reaches a row lower (331).
// Under the left sole, row 331 is shadowed grass so desaturated that the
// HSV mask takes it for robot: the mask's lowest row mixes both, and only
// excess green (lowest_row.hpp) tells the right sole's row from the grass.
TEST(Foot, ShadowedGrassUnderOneSoleIsNotTheFoot) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(40, 150, 45));
  cv::rectangle(img, cv::Point(280, 331), cv::Point(360, 350), cv::Scalar(20, 75, 22), cv::FILLED);
  draw_robot(img, 320, 200, 324);
  cv::rectangle(img, cv::Point(298, 325), cv::Point(316, 330), cv::Scalar(35, 35, 35), cv::FILLED);
  cv::rectangle(img, cv::Point(324, 325), cv::Point(342, 331), cv::Scalar(35, 35, 35), cv::FILLED);
  cv::rectangle(img, cv::Point(298, 331), cv::Point(316, 331), cv::Scalar(50, 75, 50), cv::FILLED);
  add_noise(img, 5, 2);
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 134);
  FootConfig cfg = mask_scan();
  cfg.exg_lowest_row = true;
  ASSERT_EQ(refine_fresh(cfg, img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 331.0F, 0.5F);
  EXPECT_NEAR(obs.foot_px.x, 333.0F, 1.0F);
  // The mask alone: the same row, u between the soles.
  cfg.exg_lowest_row = false;
  ASSERT_EQ(refine_fresh(cfg, img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 331.0F, 0.5F);
  EXPECT_LT(obs.foot_px.x, 325.0F);
}

TEST(Foot, UnreliableFieldFallsBackToBoxBottom) {
  FootDetector det;
  cv::Mat img = field(cv::Scalar(120, 120, 130));  // Grey carpet: no field green.
  draw_robot(img, 320, 200, 330);
  EXPECT_EQ(det.observe_frame(img), FieldColourState::kUnreliable);
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 120);
  EXPECT_EQ(det.refine(img, obs), FootStatus::kBoxBottom);
  EXPECT_FLOAT_EQ(obs.foot_px.y, 316.0F);
  EXPECT_FLOAT_EQ(obs.foot_px.x, 320.0F);
}

TEST(Foot, StaticThresholdsStillCheckTheRoi) {
  FootConfig cfg;
  cfg.auto_green = false;
  FootDetector det(cfg);
  EXPECT_EQ(det.observe_frame(field()), FieldColourState::kStatic);
  cv::Mat img = field(cv::Scalar(120, 120, 130));
  Observation obs;
  obs.box = cv::Rect2f(296, 196, 48, 120);
  EXPECT_EQ(det.refine(img, obs), FootStatus::kBoxBottom);
  img = field();
  draw_robot(img, 320, 200, 330);
  EXPECT_EQ(det.refine(img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 330.0F, 1.5F);
}

TEST(Foot, AutomaticGreenFollowsTheLightSlowly) {
  FootConfig cfg;
  cfg.auto_update_rate = 0.2;
  FootDetector det(cfg);
  // Yellowish green (hue ~45 in OpenCV units), then bluish green (~75).
  det.observe_frame(field(cv::Scalar(30, 160, 95)));
  const double first = det.field().hue_centre;
  EXPECT_NEAR(first, 45.0, 6.0);
  det.observe_frame(field(cv::Scalar(95, 160, 30)));
  const double second = det.field().hue_centre;
  EXPECT_GT(second, first);
  EXPECT_LT(second, 70.0);  // Slow: one frame moves it only part of the way.
  for (int i = 0; i < 40; ++i) det.observe_frame(field(cv::Scalar(95, 160, 30), 2 + i));
  EXPECT_NEAR(det.field().hue_centre, 75.0, 6.0);
  // A robot on the new green is still found.
  cv::Mat img = field(cv::Scalar(95, 160, 30));
  draw_robot(img, 200, 100, 260);
  Observation obs;
  obs.box = cv::Rect2f(176, 96, 48, 150);
  ASSERT_EQ(det.refine(img, obs), FootStatus::kSegmented);
  EXPECT_NEAR(obs.foot_px.y, 260.0F, 1.5F);
}

// The field-green statistics computed pixel by pixel (a vector of
// saturations and nth_element), as observe_frame() did before it read them
// from one hue x saturation histogram: hue peak, mean hue and median
// saturation of one frame. -1 hue: unreliable.
struct DirectField {
  double hue = -1.0, sat = 0.0, fraction = 0.0;
};
DirectField direct_field(const FootConfig& cfg, const cv::Mat& bgr) {
  const int y0 = static_cast<int>(bgr.rows * (1.0 - cfg.auto_region_fraction));
  const cv::Mat region = bgr.rowRange(std::clamp(y0, 0, bgr.rows - 1), bgr.rows);
  cv::Mat small, hsv;
  cv::resize(region, small, cv::Size(std::max(1, region.cols / 4), std::max(1, region.rows / 4)), 0,
             0, cv::INTER_NEAREST);
  cv::cvtColor(small, hsv, cv::COLOR_BGR2HSV);
  const auto passes = [&](const cv::Vec3b& p) {
    return p[1] >= cfg.sat_min && p[2] >= cfg.val_min && p[2] <= cfg.val_max;
  };
  std::vector<int> hist(180, 0);
  for (auto it = hsv.begin<cv::Vec3b>(); it != hsv.end<cv::Vec3b>(); ++it) {
    if (passes(*it) && (*it)[0] >= cfg.hue_min && (*it)[0] <= cfg.hue_max) ++hist[(*it)[0]];
  }
  const int hw = cfg.auto_hue_halfwidth;
  int best = -1, best_count = -1;
  for (int h = cfg.hue_min; h <= cfg.hue_max; ++h) {
    int n = 0;
    for (int k = std::max(0, h - hw); k <= std::min(179, h + hw); ++k) n += hist[k];
    if (n > best_count) {
      best_count = n;
      best = h;
    }
  }
  DirectField d;
  d.fraction = static_cast<double>(best_count) / static_cast<double>(hsv.total());
  if (d.fraction < cfg.min_field_fraction) return d;
  std::vector<int> sats;
  double sum_h = 0.0;
  for (auto it = hsv.begin<cv::Vec3b>(); it != hsv.end<cv::Vec3b>(); ++it) {
    if (passes(*it) && std::abs((*it)[0] - best) <= hw) {
      sum_h += (*it)[0];
      sats.push_back((*it)[1]);
    }
  }
  if (sats.empty()) return d;
  std::nth_element(sats.begin(), sats.begin() + static_cast<long>(sats.size() / 2), sats.end());
  d.hue = sum_h / static_cast<double>(sats.size());
  d.sat = std::max<double>(cfg.sat_min, cfg.auto_sat_fraction * sats[sats.size() / 2]);
  return d;
}

TEST(Foot, FieldEstimateEqualsThePixelByPixelStatistics) {
  // Greens across the window (and one near its edge, so the +-hw band of the
  // peak takes hues outside [hue_min, hue_max]), with robots and lines on it.
  const std::vector<cv::Scalar> greens = {{40, 150, 45}, {30, 160, 95}, {95, 160, 30},
                                          {20, 120, 110}, {70, 90, 60}};
  std::uint32_t seed = 7;
  for (const cv::Scalar& g : greens) {
    for (const int sat_min : {0, 50}) {
      FootConfig cfg;
      cfg.auto_update_rate = 1.0;  // Each frame's estimate as it is.
      cfg.sat_min = sat_min;
      cfg.hue_min = 34;            // Cuts into the yellowish greens' band.
      FootDetector det(cfg);
      cv::Mat img = field(g, ++seed);
      draw_robot(img, 200, 250, 470);
      cv::line(img, cv::Point(0, 400), cv::Point(639, 380), cv::Scalar(230, 230, 230), 5);
      const DirectField want = direct_field(cfg, img);
      const FieldColourState state = det.observe_frame(img);
      SCOPED_TRACE(::testing::Message() << "green " << g << " sat_min " << sat_min);
      EXPECT_DOUBLE_EQ(det.field().green_fraction, want.fraction);
      if (want.hue < 0.0) {
        EXPECT_EQ(state, FieldColourState::kUnreliable);
        continue;
      }
      ASSERT_EQ(state, FieldColourState::kReliable);
      EXPECT_DOUBLE_EQ(det.field().hue_centre, want.hue);
      EXPECT_DOUBLE_EQ(det.field().sat_min, want.sat);
    }
  }
}

TEST(Foot, BoxesOutsideTheImageNeverCrash) {
  FootDetector det;
  cv::Mat img = field();
  draw_robot(img, 620, 380, 479);
  det.observe_frame(img);
  for (const cv::Rect2f box :
       {cv::Rect2f(596, 376, 80, 140), cv::Rect2f(-50, -50, 40, 60), cv::Rect2f(700, 500, 40, 60),
        cv::Rect2f(10, 10, 0, 0), cv::Rect2f(NAN, 10, 20, 20), cv::Rect2f(600, 470, 40, 60)}) {
    Observation obs;
    obs.box = box;
    const FootStatus s = det.refine(img, obs);
    EXPECT_TRUE(s == FootStatus::kSegmented || s == FootStatus::kBoxBottom);
  }
  Observation obs;
  obs.box = cv::Rect2f(10, 10, 20, 20);
  EXPECT_EQ(det.refine(cv::Mat(), obs), FootStatus::kBoxBottom);
}

TEST(FootConfig, ParsesAndRejects) {
  const FootConfig c = parse_foot_config(
      config::Map::load_string("hue_min: 40\nhue_max: 80\nauto_green: false\n", "t.yaml"));
  EXPECT_EQ(c.hue_min, 40);
  EXPECT_FALSE(c.auto_green);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("hue_min: 200\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("hue_min: 80\nhue_max: 40\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("colour: 3\n", "t.yaml")),
               config::ConfigError);
  const FootConfig k = parse_foot_config(config::Map::load_string(
      "knee_gap_fraction: 0.1\nu_from_lowest_row: true\n", "t.yaml"));
  EXPECT_DOUBLE_EQ(k.knee_gap_fraction, 0.1);
  EXPECT_TRUE(k.u_from_lowest_row);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("knee_gap_fraction: 0.9\n", "t.yaml")),
               config::ConfigError);
  EXPECT_DOUBLE_EQ(
      parse_foot_config(config::Map::load_string("mark_tail_fraction: 0.05\n", "t.yaml"))
          .mark_tail_fraction,
      0.05);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("mark_tail_fraction: 0.6\n", "t.yaml")),
               config::ConfigError);
  EXPECT_FALSE(parse_foot_config(config::Map::load_string("knee_link_below: false\n", "t.yaml"))
                   .knee_link_below);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("knee_link_below: 2\n", "t.yaml")),
               config::ConfigError);
  const FootConfig e = parse_foot_config(config::Map::load_string(
      "exg_lowest_row: true\nexg_sole_fraction: 0.5\nexg_rows_up: 1\nexg_rows_down: 2\n"
      "exg_grass_below_rows: 4\nexg_line_margin: 20\n",
      "t.yaml"));
  EXPECT_TRUE(e.exg_lowest_row);
  EXPECT_DOUBLE_EQ(e.exg_sole_fraction, 0.5);
  EXPECT_EQ(e.exg_rows_up, 1);
  EXPECT_EQ(e.exg_rows_down, 2);
  EXPECT_EQ(e.exg_grass_below_rows, 4);
  EXPECT_DOUBLE_EQ(e.exg_line_margin, 20.0);
  for (const char* bad : {"exg_sole_fraction: 1.5\n", "exg_grass_below_rows: 0\n",
                          "exg_rows_up: -1\n", "exg_line_margin: 300\n", "exg_lowest_row: 3\n"}) {
    EXPECT_THROW(parse_foot_config(config::Map::load_string(bad, "t.yaml")), config::ConfigError)
        << bad;
  }
  const FootConfig l = parse_foot_config(config::Map::load_string(
      "follow_overhang_fraction: -1\nborder_run_is_line: false\n", "t.yaml"));
  EXPECT_DOUBLE_EQ(l.follow_overhang_fraction, -1.0);
  EXPECT_FALSE(l.border_run_is_line);
  EXPECT_DOUBLE_EQ(
      parse_foot_config(config::Map::load_string("nearer_margin_fraction: 0.2\n", "t.yaml"))
          .nearer_margin_fraction,
      0.2);
  EXPECT_THROW(
      parse_foot_config(config::Map::load_string("nearer_margin_fraction: -0.1\n", "t.yaml")),
      config::ConfigError);
  EXPECT_DOUBLE_EQ(parse_foot_config(config::Map::load_string("max_rise_fraction: 0.3\n", "t.yaml"))
                       .max_rise_fraction,
                   0.3);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("max_rise_fraction: 2\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(
      parse_foot_config(config::Map::load_string("follow_overhang_fraction: 1.5\n", "t.yaml")),
      config::ConfigError);
  EXPECT_THROW(parse_foot_config(config::Map::load_string("border_run_is_line: maybe\n", "t.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace twinsight::foot
