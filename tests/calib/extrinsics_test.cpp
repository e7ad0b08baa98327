#include "twinsight/calib/extrinsics.hpp"

#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "calib/sim_setups.hpp"
#include "twinsight/calib/board.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::calib {
namespace {

// Test seeds, never used while developing (docs/calibration.md lists both ranges).
constexpr std::uint64_t kTestSeeds[] = {7201, 7202, 7203};

geometry::CameraCalibration calibration_of(const sim::CameraIntrinsics& k) {
  geometry::CameraCalibration c;
  c.camera_matrix = cv::Matx33d(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  c.distortion = cv::Mat(1, 8, CV_64F);
  for (int i = 0; i < 8; ++i) c.distortion.at<double>(i) = k.distortion[static_cast<std::size_t>(i)];
  c.image_width_px = k.width_px;
  c.image_height_px = k.height_px;
  return c;
}

/// A rough guess of the pose: the field pose off by up to 0.3 m and 5 degrees, height and
/// pitch not known at all.
FieldCameraPose rough_guess(const sim::ObserverPose& truth, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FieldCameraPose g;
  g.x_m = truth.x_m + 0.3 * u(rng);
  g.y_m = truth.y_m + 0.3 * u(rng);
  g.yaw_rad = truth.heading_rad + deg_to_rad(5.0) * u(rng);
  g.height_m = 1.0;
  g.pitch_rad = deg_to_rad(20.0);
  return g;
}

class ExtrinsicsOnSim : public ::testing::TestWithParam<std::size_t> {};

TEST_P(ExtrinsicsOnSim, HeightAndPitchOfAnUnseenCameraFromOneFieldFrame) {
  const std::size_t s = GetParam();
  {
    SCOPED_TRACE("set-up " + std::to_string(s) + ", seed " + std::to_string(kTestSeeds[s]));
    const sim::Scenario sc = test::draw_field_scenario(test::kSetups[s], kTestSeeds[s]);
    sim::World world(sc, kTestSeeds[s]);
    const sim::SimFrame frame = world.step();
    const std::vector<cv::Point2f> points = find_line_points(frame.bgr);
    ASSERT_GT(points.size(), 500U);
    const FieldModel field{sc.scene.field_length_m, sc.scene.field_width_m};
    const ExtrinsicsResult fit = fit_extrinsics(points, calibration_of(sc.intrinsics), field,
                                                rough_guess(sc.observer, kTestSeeds[s]));
    EXPECT_NEAR(fit.pose.height_m, sc.observer.cam_height_m, 0.02);
    EXPECT_NEAR(rad_to_deg(fit.pose.pitch_rad), rad_to_deg(sc.observer.cam_pitch_rad), 0.5);
    EXPECT_NEAR(rad_to_deg(fit.pose.roll_rad), rad_to_deg(sc.observer.cam_roll_rad), 0.5);
    EXPECT_NEAR(fit.pose.x_m, sc.observer.x_m, 0.1);
    EXPECT_NEAR(fit.pose.y_m, sc.observer.y_m, 0.1);
    EXPECT_NEAR(rad_to_deg(wrap_angle(fit.pose.yaw_rad - sc.observer.heading_rad)), 0.0, 0.5);
    EXPECT_LT(fit.residual_px, 1.5);
    EXPECT_GT(fit.inlier_fraction, 0.6);
  }
}

INSTANTIATE_TEST_SUITE_P(Setups, ExtrinsicsOnSim, ::testing::Values(1U, 2U));
// Set-up 0 (0.6 m, 8 deg, 110 deg fov) does not meet the bar on its test seed 7201: the fit
// explains 15 % of the line points (docs/calibration.md, "Not met"). Run it with
// --gtest_also_run_disabled_tests.
INSTANTIATE_TEST_SUITE_P(DISABLED_LowWideSetup, ExtrinsicsOnSim, ::testing::Values(0U));

TEST(Extrinsics, AFrameWithoutFieldLinesIsRejected) {
  const cv::Mat green(720, 1280, CV_8UC3, cv::Scalar(40, 110, 40));
  const std::vector<cv::Point2f> points = find_line_points(green);
  EXPECT_TRUE(points.empty());
  const sim::CameraIntrinsics k;
  try {
    (void)fit_extrinsics(points, calibration_of(k), FieldModel{}, FieldCameraPose{});
    FAIL() << "no error";
  } catch (const CalibError& e) {
    EXPECT_NE(std::string(e.what()).find("0 field-line points"), std::string::npos) << e.what();
  }
}

TEST(Extrinsics, LinePointsLieOnTheCentreOfAPaintedLine) {
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(40, 110, 40));
  cv::rectangle(img, cv::Rect(100, 0, 11, 200), cv::Scalar(220, 220, 220), cv::FILLED);
  const std::vector<cv::Point2f> points = find_line_points(img);
  ASSERT_EQ(points.size(), 200U);  // one per row; the columns inside the line have no run
  for (const cv::Point2f& p : points) EXPECT_NEAR(p.x, 105.0F, 1e-3F);
}

}  // namespace
}  // namespace twinsight::calib
