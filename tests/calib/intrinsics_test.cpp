#include "twinsight/calib/intrinsics.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "calib/sim_setups.hpp"
#include "twinsight/sim/calibration_target.hpp"

namespace twinsight::calib {
namespace {

// Test seeds, never used while developing (docs/calibration.md lists both ranges).
constexpr std::uint64_t kTestSeeds[] = {7101, 7102, 7103};

struct Rendered {
  sim::CameraIntrinsics truth;
  ViewCollector collector{BoardSpec{}, 0.0};
  int offered = 0;
};

Rendered render_views(const test::Setup& setup, std::uint64_t seed, const BoardSpec& spec,
                      const sim::Chessboard& board, int count) {
  Rendered r;
  r.truth = test::draw_intrinsics(setup, seed);
  r.collector = ViewCollector(spec, 0.0);
  const sim::TargetRenderer renderer(r.truth);
  const std::vector<sim::BoardPose> poses = renderer.spread_poses(board, count, seed);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    r.collector.offer(renderer.render(board, poses[i], {}, seed + i),
                      "view " + std::to_string(i));
    ++r.offered;
  }
  return r;
}

class IntrinsicsOnSim : public ::testing::TestWithParam<std::size_t> {};

TEST_P(IntrinsicsOnSim, ChessboardFxWithinHalfAPercentOnAnUnseenCamera) {
  const BoardSpec spec = BoardSpec::parse("9x6", 0.06, 0.0);
  const sim::Chessboard board{10, 7, 0.06, 0.04, {}};
  const std::size_t s = GetParam();
  {
    SCOPED_TRACE("set-up " + std::to_string(s) + ", seed " + std::to_string(kTestSeeds[s]));
    const Rendered r = render_views(test::kSetups[s], kTestSeeds[s], spec, board, 20);
    ASSERT_GE(r.collector.views().size(), 15U);
    const IntrinsicsResult fit = calibrate_views(r.collector, r.offered);
    const cv::Matx33d& k = fit.calibration.camera_matrix;
    EXPECT_NEAR(k(0, 0), r.truth.fx_px, 0.005 * r.truth.fx_px);
    EXPECT_NEAR(k(1, 1), r.truth.fy_px, 0.005 * r.truth.fy_px);
    EXPECT_NEAR(k(0, 2), r.truth.cx_px, 3.0);
    EXPECT_NEAR(k(1, 2), r.truth.cy_px, 3.0);
    EXPECT_LT(fit.rms_px, 0.3);
    ASSERT_EQ(fit.view_rms_px.size(), r.collector.views().size());
    EXPECT_NE(check_coverage(r.collector.views(), r.collector.image_size()).verdict,
              CoverageVerdict::kFail);
  }
}

INSTANTIATE_TEST_SUITE_P(Setups, IntrinsicsOnSim, ::testing::Values(0U, 1U, 2U));

TEST(Intrinsics, CharucoBoardCalibratesToo) {
  const BoardSpec spec = BoardSpec::parse("charuco:10x7", 0.06, 0.045);
  const cv::Ptr<cv::aruco::CharucoBoard> printed = cv::aruco::CharucoBoard::create(
      10, 7, 0.06F, 0.045F, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
  sim::Chessboard board{10, 7, 0.06, 0.04, {}};
  printed->draw(cv::Size(1000, 700), board.texture, 0, 1);
  const Rendered r = render_views(test::kSetups[1], kTestSeeds[1], spec, board, 14);
  ASSERT_GE(r.collector.views().size(), 10U);
  const IntrinsicsResult fit = calibrate_views(r.collector, r.offered);
  EXPECT_NEAR(fit.calibration.camera_matrix(0, 0), r.truth.fx_px, 0.005 * r.truth.fx_px);
  EXPECT_LT(fit.rms_px, 0.5);
}

TEST(Intrinsics, AWrittenFileIsReadBackByTheCameraModel) {
  const BoardSpec spec = BoardSpec::parse("9x6", 0.06, 0.0);
  const sim::Chessboard board{10, 7, 0.06, 0.04, {}};
  const Rendered r = render_views(test::kSetups[2], kTestSeeds[2], spec, board, 10);
  const IntrinsicsResult fit = calibrate_views(r.collector, r.offered);
  const std::string path =
      (std::filesystem::temp_directory_path() / "calib_intrinsics_test.yaml").string();
  fit.calibration.save(path);
  const geometry::CameraCalibration back = geometry::CameraCalibration::load(path);
  EXPECT_EQ(back.image_width_px, 640);
  EXPECT_EQ(back.image_height_px, 360);
  for (int i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(back.camera_matrix.val[i], fit.calibration.camera_matrix.val[i]);
  }
  ASSERT_EQ(back.distortion.total(), 8U);
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(back.distortion.at<double>(i), fit.calibration.distortion.at<double>(i));
  }
  std::filesystem::remove(path);
}

TEST(Coverage, BoardsOnlyInTheCentreFailAndNameTheMissedCells) {
  BoardView v;
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 9; ++i) v.image_px.emplace_back(500.0F + 30.0F * i, 250.0F + 30.0F * j);
  }
  const Coverage c = check_coverage({v}, cv::Size(1280, 720));
  EXPECT_EQ(c.verdict, CoverageVerdict::kFail);
  ASSERT_FALSE(c.missing.empty());
  EXPECT_EQ(c.missing.front(), "top-left corner cell (0,0)");
  BoardView corners;
  for (int r = 0; r < 4; ++r) {
    for (int col = 0; col < 6; ++col) {
      corners.image_px.emplace_back(1280.0F * (col + 0.5F) / 6.0F, 720.0F * (r + 0.5F) / 4.0F);
    }
  }
  EXPECT_EQ(check_coverage({corners}, cv::Size(1280, 720)).verdict, CoverageVerdict::kGood);
  corners.image_px.erase(corners.image_px.begin());  // the top-left cell
  EXPECT_EQ(check_coverage({corners}, cv::Size(1280, 720)).verdict, CoverageVerdict::kWarn);
}

}  // namespace
}  // namespace twinsight::calib
