// detect::judge_box_size: boxes of upright objects of known height seen by a known camera.
#include "twinsight/detect/size_gate.hpp"

#include <gtest/gtest.h>

#include <optional>

namespace twinsight::detect {
namespace {

geometry::CameraModel camera() {
  geometry::CameraCalibration c;
  c.camera_matrix = cv::Matx33d(700, 0, 640, 0, 700, 360, 0, 0, 1);
  c.distortion = cv::Mat::zeros(1, 5, CV_64F);
  c.image_width_px = 1280;
  c.image_height_px = 720;
  return {c, {1.2, 0.2, 0.0, 0.0}};
}

/// The box of an upright object `height_m` tall and 0.3 m wide standing at (x, y).
cv::Rect2f box_of(const geometry::CameraModel& cam, double x_m, double y_m, double height_m) {
  const std::optional<cv::Point2f> bottom = cam.point_to_pixel({x_m, y_m, 0.0});
  const std::optional<cv::Point2f> top = cam.point_to_pixel({x_m, y_m, height_m});
  const std::optional<cv::Point2f> side = cam.point_to_pixel({x_m, y_m + 0.15, 0.0});
  EXPECT_TRUE(bottom && top && side);
  const float half_w = bottom->x - side->x;
  return {bottom->x - half_w, top->y, 2.0F * half_w, bottom->y - top->y};
}

TEST(SizeGate, RobotSizedBoxesPassOthersAreRejected) {
  const geometry::CameraModel cam = camera();
  SizeGateConfig cfg;
  cfg.enabled = true;
  for (const double x_m : {2.0, 3.5, 6.0}) {
    EXPECT_EQ(judge_box_size(box_of(cam, x_m, 0.4, 0.88), cam, 720, cfg), BoxSize::kPlausible)
        << x_m;
    EXPECT_EQ(judge_box_size(box_of(cam, x_m, 0.4, 0.3), cam, 720, cfg), BoxSize::kTooShort)
        << "a ball-sized object at " << x_m;
    EXPECT_EQ(judge_box_size(box_of(cam, x_m, 0.4, 1.75), cam, 720, cfg), BoxSize::kTooTall)
        << "a person at " << x_m;
  }
}

TEST(SizeGate, BoxesCutByTheImageEdgeOrAboveTheHorizonAreNotJudged) {
  const geometry::CameraModel cam = camera();
  SizeGateConfig cfg;
  cfg.enabled = true;
  EXPECT_EQ(judge_box_size({600, 500, 80, 220}, cam, 720, cfg), BoxSize::kNotJudged)
      << "bottom on the image's lower edge";
  EXPECT_EQ(judge_box_size({600, 1, 80, 60}, cam, 720, cfg), BoxSize::kNotJudged)
      << "top on the image's upper edge";
  EXPECT_EQ(judge_box_size({600, 20, 40, 20}, cam, 720, cfg), BoxSize::kNotJudged)
      << "bottom above the horizon";
  cfg.enabled = false;
  EXPECT_EQ(judge_box_size(box_of(cam, 3.0, 0.0, 0.3), cam, 720, cfg), BoxSize::kNotJudged);
}

TEST(SizeGate, ConfigRejectsAnEmptyRange) {
  EXPECT_THROW(parse_size_gate_config(
                   config::Map::load_string("min_height_m: 1.0\nmax_height_m: 0.9\n", "t.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace twinsight::detect
