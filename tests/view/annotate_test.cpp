#include "twinsight/view/annotate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "twinsight/core/angle.hpp"

namespace twinsight::view {
namespace {

/// Pixels that differ between a and b inside `r`.
int changed(const cv::Mat& a, const cv::Mat& b, cv::Rect r) {
  r &= cv::Rect(0, 0, a.cols, a.rows);
  cv::Mat d;
  cv::absdiff(a(r), b(r), d);
  cv::Mat g;
  cv::cvtColor(d, g, cv::COLOR_BGR2GRAY);
  return cv::countNonZero(g);
}

Observation detection(cv::Rect2f box, cv::Point2d ground_m, double abs_heading_rad) {
  Observation o;
  o.box = box;
  o.score = 1.0F;
  o.has_heading = true;
  o.heading_confidence = 0.8;
  o.foot_status = FootStatus::kSegmented;
  o.foot_px = {box.x + box.width / 2, box.y + box.height};
  o.ground_status = GroundStatus::kValid;
  o.ground_xy_m = ground_m;
  o.abs_heading_rad = abs_heading_rad;
  return o;
}

Scene one_robot_scene() {
  Scene s;
  s.seq = 42;
  s.stamp_ns = 1'500'000'000;
  const Observation o = detection({300, 300, 60, 120}, {3.0, 0.5}, 0.3);
  s.observations.push_back(o);
  TrackletMark t;
  t.id = 7;
  t.state = track::TrackletState::kConfirmed;
  t.box = o.box;
  t.detected = true;
  t.obs = o;
  s.tracklets.push_back(t);
  ident::RobotEstimate r;
  r.robot_id = 2;
  r.state = ident::IdState::kIdentified;
  r.tracklet_id = 7;
  r.ground_xy_m = {3.0, 0.5};
  r.heading_rad = 0.35;
  r.confidence = 0.9;
  s.robots.push_back(r);
  return s;
}

const cv::Mat kGreen(720, 1280, CV_8UC3, cv::Scalar(40, 140, 40));

TEST(Annotate, KeepsSizeAndTypeAndLeavesTheInputAlone) {
  const cv::Mat in = kGreen.clone();
  const cv::Mat out = annotate(in, one_robot_scene(), {});
  EXPECT_EQ(out.size(), in.size());
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(changed(in, kGreen, {0, 0, in.cols, in.rows}), 0);
}

TEST(Annotate, DrawsTheTrackletBoxLabelFootPointAndDial) {
  const Scene s = one_robot_scene();
  const cv::Mat out = annotate(kGreen, s, {});
  // The box's edges, in the robot's colour.
  const cv::Vec3b edge = out.at<cv::Vec3b>(360, 300);
  const cv::Scalar c = robot_colour(2);
  EXPECT_EQ(edge, cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]),
                            static_cast<uchar>(c[2])));
  // The inside of the box is untouched.
  EXPECT_EQ(changed(out, kGreen, {310, 330, 40, 60}), 0);
  // Foot point (magenta, segmented) at the box's bottom centre.
  EXPECT_EQ(out.at<cv::Vec3b>(420, 330), cv::Vec3b(255, 0, 255));
  // Label below the box, dial above it.
  EXPECT_GT(changed(out, kGreen, {300, 422, 200, 16}), 50);
  EXPECT_GT(changed(out, kGreen, {310, 256, 40, 40}), 30);
  // Far from everything (left middle of the frame): untouched.
  EXPECT_EQ(changed(out, kGreen, {0, 200, 250, 400}), 0);
}

TEST(Annotate, DialShowsSeenAndBroadcastArrowsInTheirColours) {
  Scene s = one_robot_scene();
  // Seen heading straight ahead (up), broadcast to the left (observer frame).
  s.tracklets[0].obs.abs_heading_rad = 0.0;
  s.robots[0].heading_rad = kPi / 2;
  AnnotateOptions opt;
  opt.map_size_px = 0;
  const cv::Mat out = annotate(kGreen, s, opt);
  const cv::Point centre(330, 300 - 16 - 4);
  // Up from the centre: yellow (seen); left of it: cyan (broadcast).
  const cv::Vec3b up = out.at<cv::Vec3b>(centre.y - 8, centre.x);
  const cv::Vec3b left = out.at<cv::Vec3b>(centre.y, centre.x - 8);
  EXPECT_GT(up[2], 200);  // red+green = yellow
  EXPECT_LT(up[0], 60);
  EXPECT_GT(left[0], 200);  // blue+green = cyan
  EXPECT_LT(left[2], 60);
}

TEST(Annotate, NoBroadcastArrowWhenTheStreamIsStale) {
  Scene s = one_robot_scene();
  s.tracklets[0].obs.abs_heading_rad = 0.0;
  s.robots[0].heading_rad = kPi / 2;
  s.robots[0].state = ident::IdState::kPositionOnly;
  AnnotateOptions opt;
  opt.map_size_px = 0;
  const cv::Mat out = annotate(kGreen, s, opt);
  const cv::Vec3b left = out.at<cv::Vec3b>(300 - 20, 330 - 8);
  EXPECT_EQ(left, kGreen.at<cv::Vec3b>(0, 0));
}

TEST(Annotate, MapShowsTheRobotAtItsGroundPosition) {
  Scene s = one_robot_scene();
  AnnotateOptions opt;
  const cv::Mat out = annotate(kGreen, s, opt);
  const cv::Rect m = map_rect(out.size(), opt);
  ASSERT_GT(m.area(), 0);
  EXPECT_EQ(m.br(), cv::Point(1280 - 4, 720 - 4));
  const cv::Point2d p = map_pixel(m, opt.map_range_m, s.robots[0].ground_xy_m);
  // 3 m ahead, 0.5 m left of the observer: above and left of the bottom centre.
  EXPECT_LT(p.y, m.y + m.height - 12);
  EXPECT_LT(p.x, m.x + m.width / 2.0);
  const cv::Scalar c = robot_colour(2);
  const cv::Vec3b disc = out.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)) + 3,
                                           static_cast<int>(std::lround(p.x)) - 3);
  EXPECT_EQ(disc, cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]),
                            static_cast<uchar>(c[2])));
  // The observer triangle (white) at the bottom centre.
  const cv::Point2d o = map_pixel(m, opt.map_range_m, {0, 0});
  EXPECT_EQ(out.at<cv::Vec3b>(static_cast<int>(o.y), static_cast<int>(o.x)),
            cv::Vec3b(255, 255, 255));
}

TEST(Annotate, MapScaleIsMetric) {
  const cv::Rect m(0, 0, 240, 240);
  const cv::Point2d a = map_pixel(m, 8.0, {0, 0});
  const cv::Point2d b = map_pixel(m, 8.0, {8.0, 0});
  const cv::Point2d l = map_pixel(m, 8.0, {0, 4.0});
  EXPECT_DOUBLE_EQ(a.y - b.y, 240 - 24);          // the full range spans the map minus margins
  EXPECT_DOUBLE_EQ(a.x - l.x, (240 - 24) / 2.0);  // +y (left) is to the left
}

TEST(Annotate, HeaderShowsTheStatusLine) {
  AnnotateOptions with;
  with.status_line = "status: src=sim:crossing state=streaming fps_in=30.0 fps_out=30.0";
  AnnotateOptions without;
  const cv::Mat a = annotate(kGreen, {}, with);
  const cv::Mat b = annotate(kGreen, {}, without);
  // A second header line with the status text.
  EXPECT_GT(changed(a, b, {0, 20, 640, 20}), 50);
  EXPECT_EQ(changed(a, b, {0, 60, 1280, 600}), 0);
}

TEST(Annotate, LongStatusLineWrapsInsideTheImage) {
  AnnotateOptions opt;
  opt.map_size_px = 0;
  opt.status_line = std::string(40, 'x') + " " + std::string(40, 'y') + " " + std::string(40, 'z');
  const cv::Mat small(200, 320, CV_8UC3, cv::Scalar::all(90));
  const cv::Mat out = annotate(small, {}, opt);
  // Four lines: header (may overflow), then three wrapped words.
  EXPECT_GT(changed(out, small, {0, 3 * 17 + 6, 320, 17}), 20);
}

TEST(Annotate, ScalesSceneCoordinatesWithTheImage) {
  AnnotateOptions opt;
  opt.image_scale = 0.5;
  opt.map_size_px = 0;
  const Scene s = one_robot_scene();
  const cv::Mat out = annotate(kGreen, s, opt);
  ASSERT_EQ(out.size(), cv::Size(640, 360));
  const cv::Scalar c = robot_colour(2);
  EXPECT_EQ(
      out.at<cv::Vec3b>(180, 150),
      cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2])));
}

TEST(Annotate, EmptyAndOddInputsDoNotCrash) {
  Scene odd = one_robot_scene();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  odd.observations[0].box = {-5000, 1e9F, 1e9F, 3};
  odd.observations[0].foot_px = {static_cast<float>(nan), 3};
  odd.observations[0].ground_xy_m = {nan, 1e300};
  odd.tracklets[0].box = {static_cast<float>(nan), 0, 10, 10};
  odd.robots[0].ground_xy_m = {-1e12, 1e12};
  odd.robots[0].heading_rad = std::numeric_limits<double>::infinity();
  ident::RobotEstimate lost;
  lost.robot_id = -3;
  odd.robots.push_back(lost);
  AnnotateOptions opt;
  opt.image_scale = -1;  // invalid: treated as 1
  opt.map_range_m = 0;   // no map
  EXPECT_EQ(annotate(cv::Mat(), odd, opt).size(), cv::Size(640, 360));
  EXPECT_EQ(annotate(cv::Mat(), {}, {}).type(), CV_8UC3);
  EXPECT_EQ(annotate(cv::Mat(1, 1, CV_8UC3), odd, {}).size(), cv::Size(1, 1));
  EXPECT_EQ(annotate(cv::Mat(50, 60, CV_8UC1, cv::Scalar(7)), odd, {}).type(), CV_8UC3);
  EXPECT_EQ(annotate(cv::Mat(50, 60, CV_8UC4, cv::Scalar::all(7)), odd, {}).type(), CV_8UC3);
  EXPECT_EQ(annotate(cv::Mat(50, 60, CV_16UC1, cv::Scalar(7000)), odd, {}).type(), CV_8UC3);
  EXPECT_EQ(annotate(cv::Mat(50, 60, CV_32FC3, cv::Scalar::all(0.5)), odd, {}).type(), CV_8UC3);
  EXPECT_EQ(annotate(cv::Mat(50, 60, CV_8UC2, cv::Scalar::all(1)), odd, {}).type(), CV_8UC3);
}

TEST(Annotate, IsDeterministic) {
  const Scene s = one_robot_scene();
  AnnotateOptions opt;
  opt.status_line = "status: x";
  const cv::Mat a = annotate(kGreen, s, opt);
  const cv::Mat b = annotate(kGreen, s, opt);
  EXPECT_EQ(changed(a, b, {0, 0, a.cols, a.rows}), 0);
}

}  // namespace
}  // namespace twinsight::view
