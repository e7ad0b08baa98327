#include "twinsight/geometry/camera.hpp"

#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "twinsight/core/angle.hpp"

namespace twinsight::geometry {
namespace {

CameraCalibration rational_calibration() {
  CameraCalibration c;
  c.camera_matrix = cv::Matx33d(900, 0, 640, 0, 905, 360, 0, 0, 1);
  c.distortion = (cv::Mat_<double>(1, 8) << -0.28, 0.09, 0.001, -0.0005, 0.01, 0.05, -0.02,
                  0.03);
  c.image_width_px = 1280;
  c.image_height_px = 720;
  return c;
}

CameraCalibration pinhole() {
  CameraCalibration c;
  c.camera_matrix = cv::Matx33d(800, 0, 640, 0, 800, 360, 0, 0, 1);
  c.distortion = cv::Mat::zeros(1, 5, CV_64F);
  c.image_width_px = 1280;
  c.image_height_px = 720;
  return c;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(TWINSIGHT_BINARY_DIR) + "/geometry_test_" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(CameraModel, PrincipalPointHitsGroundAtHeightOverTanPitch) {
  for (const double h : {0.45, 0.6, 1.2}) {
    for (const double p : {0.2, 0.5, 1.0}) {
      const CameraModel cam(pinhole(), {h, p, 0.0, 0.0});
      const auto g = cam.pixel_to_ground({640.0F, 360.0F});
      ASSERT_TRUE(g.has_value());
      EXPECT_NEAR(g->x, h / std::tan(p), 1e-6);
      EXPECT_NEAR(g->y, 0.0, 1e-9);
    }
  }
}

TEST(CameraModel, HandComputedOffAxisPixel) {
  // Pitch 0.4, pixel 100 px right of and 80 px below the principal point.
  const double h = 0.6, p = 0.4, f = 800.0;
  const CameraModel cam(pinhole(), {h, p, 0.0, 0.0});
  const auto g = cam.pixel_to_ground({740.0F, 440.0F});
  ASSERT_TRUE(g.has_value());
  // Optical ray (x, y, 1) = (100/f, 80/f, 1); observer: forward = cos p - y sin p ... by hand:
  const double xr = 100.0 / f, yr = 80.0 / f;
  const double fwd = std::cos(p) * 1.0 - std::sin(p) * yr;
  const double down = std::sin(p) * 1.0 + std::cos(p) * yr;
  const double t = h / down;
  EXPECT_NEAR(g->x, t * fwd, 1e-6);
  EXPECT_NEAR(g->y, -t * xr, 1e-6);  // right of centre = negative y (left).
  EXPECT_LT(cam.bearing({740.0F, 440.0F}), 0.0);
}

TEST(CameraModel, YawTurnsTheGroundPointLeft) {
  const double h = 0.6, p = 0.5, yaw = 0.3;
  const CameraModel cam(pinhole(), {h, p, 0.0, yaw});
  const auto g = cam.pixel_to_ground({640.0F, 360.0F});
  ASSERT_TRUE(g.has_value());
  const double d = h / std::tan(p);
  EXPECT_NEAR(g->x, d * std::cos(yaw), 1e-6);
  EXPECT_NEAR(g->y, d * std::sin(yaw), 1e-6);
  EXPECT_NEAR(cam.bearing({640.0F, 360.0F}), yaw, 1e-9);
}

TEST(CameraModel, RollKeepsPrincipalPointAndTiltsHorizon) {
  const CameraModel level(pinhole(), {0.6, 0.3, 0.0, 0.0});
  const CameraModel rolled(pinhole(), {0.6, 0.3, 0.1, 0.0});
  const auto a = level.pixel_to_ground({640.0F, 360.0F});
  const auto b = rolled.pixel_to_ground({640.0F, 360.0F});
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(a->x, b->x, 1e-9);
  EXPECT_NEAR(a->y, b->y, 1e-9);
  const auto hl = rolled.horizon_v_px(100.0), hr = rolled.horizon_v_px(1180.0);
  ASSERT_TRUE(hl && hr);
  EXPECT_GT(std::abs(*hl - *hr), 50.0);
}

TEST(CameraModel, HorizonRowAtPinholeIsFTanPitchAbovePrincipalPoint) {
  const double p = 0.25;
  const CameraModel cam(pinhole(), {0.6, p, 0.0, 0.0});
  const auto v = cam.horizon_v_px(640.0);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(*v, 360.0 - 800.0 * std::tan(p), 1e-2);
  EXPECT_FALSE(cam.pixel_to_ground({640.0F, static_cast<float>(*v - 2.0)}).has_value());
  EXPECT_TRUE(cam.pixel_to_ground({640.0F, static_cast<float>(*v + 2.0)}).has_value());
}

TEST(CameraModel, PixelGroundPixelRoundTripWithRationalDistortion) {
  const CameraModel cam(rational_calibration(), {0.62, 0.45, 0.03, -0.05});
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0F, 1279.0F), v(300.0F, 719.0F);
  int checked = 0;
  double worst_px = 0.0;
  for (int i = 0; i < 500; ++i) {
    const cv::Point2f px(u(rng), v(rng));
    const auto g = cam.pixel_to_ground(px);
    if (!g) continue;
    const auto back = cam.ground_to_pixel(*g);
    ASSERT_TRUE(back.has_value());
    worst_px = std::max(worst_px, cv::norm(*back - px));
    ++checked;
  }
  EXPECT_GT(checked, 400);
  EXPECT_LT(worst_px, 0.01);
}

TEST(CameraModel, GroundPixelGroundRoundTrip) {
  const CameraModel cam(rational_calibration(), {0.62, 0.4, 0.0, 0.0});
  for (double x = 1.0; x <= 5.0; x += 0.5) {
    for (double y = -1.5; y <= 1.5; y += 0.5) {
      const auto px = cam.ground_to_pixel({x, y});
      ASSERT_TRUE(px.has_value());
      if (px->x < 0 || px->x >= 1280 || px->y < 0 || px->y >= 720) continue;
      const auto g = cam.pixel_to_ground(*px);
      ASSERT_TRUE(g.has_value());
      EXPECT_NEAR(g->x, x, 1e-3 * x);
      EXPECT_NEAR(g->y, y, 1e-3 * x);
    }
  }
}

TEST(CameraModel, UprightHeightOfAPointAboveAGroundPoint) {
  const CameraModel cam(rational_calibration(), {1.1, 0.35, 0.02, 0.1});
  for (const double h_m : {0.3, 0.88, 1.5}) {
    const cv::Vec3d foot(3.2, -0.7, 0.0);
    const auto bottom = cam.point_to_pixel(foot);
    const auto top = cam.point_to_pixel(foot + cv::Vec3d(0.0, 0.0, h_m));
    ASSERT_TRUE(bottom && top);
    const auto got = cam.upright_height_m(*bottom, *top);
    ASSERT_TRUE(got);
    EXPECT_NEAR(*got, h_m, 1e-3) << "height " << h_m;
  }
  // A bottom pixel above the horizon stands nowhere.
  EXPECT_FALSE(cam.upright_height_m({640.0F, 0.0F}, {640.0F, 0.0F}));
}

TEST(CameraModel, PointBehindCameraHasNoPixel) {
  const CameraModel cam(pinhole(), {0.6, 0.3, 0.0, 0.0});
  EXPECT_FALSE(cam.ground_to_pixel({-2.0, 0.0}).has_value());
  EXPECT_TRUE(cam.point_to_pixel(cv::Vec3d(3.0, 0.0, 0.6)).has_value());
}

TEST(CameraModel, LocateFillsObservation) {
  const CameraModel cam(pinhole(), {0.6, 0.5, 0.0, 0.0});
  Observation obs;
  obs.foot_px = {640.0F, 360.0F};
  obs.has_heading = true;
  obs.rel_heading_rad = kPi;
  EXPECT_EQ(cam.locate(obs, 0.5), GroundStatus::kValid);
  EXPECT_NEAR(obs.ground_xy_m.x, 0.6 / std::tan(0.5), 1e-6);
  EXPECT_NEAR(obs.bearing_rad, 0.0, 1e-9);
  EXPECT_NEAR(obs.abs_heading_rad, wrap_angle(kPi + 0.5), 1e-9);
  EXPECT_EQ(cam.locate(obs, 0.5, 0.1), GroundStatus::kValid);
  EXPECT_NEAR(obs.ground_xy_m.x, 0.6 / std::tan(0.5) + 0.1, 1e-6);
  EXPECT_NEAR(obs.ground_xy_m.y, 0.0, 1e-9);
  obs.foot_px = {640.0F, 0.0F};  // 0.42 rad above the axis: sky for pitch 0.2.
  const CameraModel level(pinhole(), {0.6, 0.2, 0.0, 0.0});
  EXPECT_EQ(level.locate(obs, 0.0), GroundStatus::kAboveHorizon);
}

TEST(CameraModel, LocateTakesTheBearingFromTheBoxCentreColumn) {
  const CameraModel cam(pinhole(), {0.6, 0.5, 0.0, 0.0});
  Observation obs;
  obs.box = cv::Rect2f(600.0F, 200.0F, 80.0F, 160.0F);  // centre column 640
  obs.foot_px = {615.0F, 360.0F};                       // one foot, left of the axis
  EXPECT_EQ(cam.locate(obs, 0.0, 0.0, GroundColumn::kFoot), GroundStatus::kValid);
  EXPECT_GT(obs.bearing_rad, 0.01);
  EXPECT_EQ(cam.locate(obs, 0.0, 0.1, GroundColumn::kBoxCentre), GroundStatus::kValid);
  EXPECT_NEAR(obs.bearing_rad, 0.0, 1e-9);
  EXPECT_NEAR(obs.ground_xy_m.x, 0.6 / std::tan(0.5) + 0.1, 1e-6);
  EXPECT_NEAR(obs.ground_xy_m.y, 0.0, 1e-9);
  EXPECT_FLOAT_EQ(obs.foot_px.x, 615.0F);  // the foot pixel itself is left alone
  // Heading-dependent offset: 0.1 - 0.04 cos(rho) when the heading is known.
  const double x0 = 0.6 / std::tan(0.5);
  obs.has_heading = true;
  obs.rel_heading_rad = 0.0;  // toes nearest
  cam.locate(obs, 0.0, 0.1, GroundColumn::kBoxCentre, 0.04);
  EXPECT_NEAR(obs.ground_xy_m.x, x0 + 0.06, 1e-6);
  obs.rel_heading_rad = kPi;  // heels nearest
  cam.locate(obs, 0.0, 0.1, GroundColumn::kBoxCentre, 0.04);
  EXPECT_NEAR(obs.ground_xy_m.x, x0 + 0.14, 1e-6);
  obs.has_heading = false;
  cam.locate(obs, 0.0, 0.1, GroundColumn::kBoxCentre, 0.04);
  EXPECT_NEAR(obs.ground_xy_m.x, x0 + 0.1, 1e-6);
  const CameraConfig foot = parse_camera_config(
      config::Map::load_string("ground_column: foot\n", "t.yaml"));
  EXPECT_EQ(foot.ground_column, GroundColumn::kFoot);
  EXPECT_DOUBLE_EQ(parse_camera_config(config::Map::load_string("foot_to_centre_cos_m: -0.1\n",
                                                                "t.yaml"))
                       .foot_to_centre_cos_m,
                   -0.1);
  EXPECT_THROW(parse_camera_config(config::Map::load_string("foot_to_centre_cos_m: 0.7\n", "t.yaml")),
               config::ConfigError);
  EXPECT_EQ(CameraConfig{}.ground_column, GroundColumn::kBoxCentre);
  EXPECT_THROW(parse_camera_config(config::Map::load_string("ground_column: head\n", "t.yaml")),
               config::ConfigError);
}

TEST(Heading, RelativeAbsoluteConversion) {
  // A robot straight ahead facing the camera of an observer heading 0: psi = pi.
  EXPECT_NEAR(std::abs(relative_to_absolute(kPi, 0.0, 0.0)), kPi, 1e-12);
  // Observer faces +y (pi/2), robot 30 deg to its left, robot shows its back:
  EXPECT_NEAR(relative_to_absolute(0.0, kPi / 2, deg_to_rad(30)), deg_to_rad(120), 1e-12);
  // Wrapping: 170 + 20 deg = -170 deg.
  EXPECT_NEAR(relative_to_absolute(deg_to_rad(170), deg_to_rad(20), 0.0), deg_to_rad(-170),
              1e-12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a(-10.0, 10.0);
  for (int i = 0; i < 100; ++i) {
    const double rho = wrap_angle(a(rng)), obs = a(rng), b = a(rng);
    const double psi = relative_to_absolute(rho, obs, b);
    EXPECT_LE(angle_distance(absolute_to_relative(psi, obs, b), rho), 1e-9);
  }
}

TEST(CameraCalibration, LoadsOpenCvToolKeysAndDefaultFile) {
  const std::string path = write_temp("tool.yaml", R"(%YAML:1.0
---
image_width: 640
image_height: 480
cameraMatrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]
distCoeffs: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
)");
  const CameraCalibration c = CameraCalibration::load(path);
  EXPECT_EQ(c.image_width_px, 640);
  EXPECT_DOUBLE_EQ(c.camera_matrix(0, 2), 320.0);
  EXPECT_EQ(c.distortion.cols, 5);
  EXPECT_DOUBLE_EQ(c.distortion.at<double>(0, 0), -0.1);

  const CameraCalibration d =
      CameraCalibration::load(std::string(TWINSIGHT_SOURCE_DIR) + "/data/camera/sim_1280x720.yaml");
  EXPECT_EQ(d.image_width_px, 1280);
  EXPECT_EQ(d.image_height_px, 720);
  EXPECT_EQ(d.distortion.cols, 8);
}

TEST(CameraCalibration, SaveLoadRoundTrip) {
  const std::string path = std::string(TWINSIGHT_BINARY_DIR) + "/geometry_test_rt.yaml";
  const CameraCalibration c = rational_calibration();
  c.save(path);
  const CameraCalibration d = CameraCalibration::load(path);
  EXPECT_EQ(cv::norm(cv::Mat(c.camera_matrix), cv::Mat(d.camera_matrix)), 0.0);
  EXPECT_EQ(cv::norm(c.distortion, d.distortion), 0.0);
}

void expect_error(const std::string& path, const std::string& fragment) {
  try {
    CameraCalibration::load(path);
    FAIL() << "expected CalibrationError for " << path;
  } catch (const CalibrationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(CameraCalibration, ErrorsNameFileAndKey) {
  const std::string k3 =
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
      "   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n";
  const std::string d8 =
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 8\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0., 0., 0., 0. ]\n";
  const std::string size = "image_width: 640\nimage_height: 480\n";
  const std::string head = "%YAML:1.0\n---\n";
  expect_error(write_temp("nok.yaml", head + d8 + size), "camera_matrix");
  expect_error(write_temp("nod.yaml", head + k3 + size), "distortion_coefficients");
  expect_error(write_temp("k2.yaml", head +
                                        "camera_matrix: !!opencv-matrix\n   rows: 2\n   cols: 3\n"
                                        "   dt: d\n   data: [ 1., 0., 0., 0., 1., 0. ]\n" +
                                        d8 + size),
               "camera_matrix: got 2x3");
  expect_error(write_temp("d6.yaml", head + k3 +
                                         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n"
                                         "   cols: 6\n   dt: d\n   data: [ 0., 0., 0., 0., 0., 0. ]\n" +
                                         size),
               "distortion_coefficients: got 1x6");
  expect_error(write_temp("nosize.yaml", head + k3 + d8 + "image_width: 640\n"), "image_height");
  expect_error(write_temp("garbage.yaml", "%YAML:1.0\n---\n: : [\n"), "calibration file");
  expect_error(std::string(TWINSIGHT_BINARY_DIR) + "/does_not_exist.yaml", "cannot open");
}

TEST(CameraConfig, ParsesKeysAndRejectsUnknown) {
  const auto m = config::Map::load_string(
      "calibration_file: x.yaml\nheight_m: 0.7\npitch_rad: 0.4\nobserver_heading_rad: 1.0\n",
      "t.yaml");
  const CameraConfig c = parse_camera_config(m);
  EXPECT_EQ(c.calibration_file, "x.yaml");
  EXPECT_DOUBLE_EQ(c.height_m, 0.7);
  EXPECT_DOUBLE_EQ(c.pose().pitch_rad, 0.4);
  EXPECT_DOUBLE_EQ(c.observer_heading_rad, 1.0);
  EXPECT_THROW(parse_camera_config(config::Map::load_string("pitch_deg: 20\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_camera_config(config::Map::load_string("height_m: -1\n", "t.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace twinsight::geometry
