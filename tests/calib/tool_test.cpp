// `twinsight calibrate` end to end: sim board renders -> a calibration file that
// twinsightd accepts and runs with; bad input named in the error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "blackbox/proc.hpp"
#include "calib/sim_setups.hpp"
#include "twinsight/geometry/camera.hpp"
#include "twinsight/sim/calibration_target.hpp"

namespace twinsight::calib {
namespace {

namespace fs = std::filesystem;
using blackbox::Proc;

const std::string kCli = TWINSIGHT_BINARY_DIR "/twinsight";
const std::string kDaemon = TWINSIGHT_BINARY_DIR "/twinsightd";
constexpr std::uint64_t kTestSeed = 7301;  // never used while developing

class CalibrateTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("calib_tool_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Board renders of set-up 1's camera written as PNGs; their paths.
  std::vector<std::string> write_board_views(int count) {
    const sim::TargetRenderer renderer(test::draw_intrinsics(test::kSetups[1], kTestSeed));
    const sim::Chessboard board{10, 7, 0.06, 0.04, {}};
    std::vector<std::string> paths;
    int i = 0;
    for (const sim::BoardPose& pose : renderer.spread_poses(board, count, kTestSeed)) {
      paths.push_back((dir_ / ("view" + std::to_string(i) + ".png")).string());
      EXPECT_TRUE(cv::imwrite(paths.back(), renderer.render(board, pose, {}, kTestSeed + i)));
      ++i;
    }
    return paths;
  }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  /// A daemon config reading the board views as its camera, with `calibration`.
  std::string daemon_config(const std::string& calibration) {
    return write("daemon_" + fs::path(calibration).stem().string() + ".yaml",
                 "source:\n  uri: 'folder:" + (dir_ / "frames").string() +
                     "'\npipeline:\n  consume: oldest\ncamera:\n  calibration_file: '" +
                     calibration + "'\n");
  }

  fs::path dir_;
};

TEST_F(CalibrateTool, WritesAFileTwinsightdAcceptsAndRunsWith) {
  std::vector<std::string> args = {kCli, "calibrate", "intrinsics", "--images"};
  for (const std::string& p : write_board_views(12)) args.push_back(p);
  const std::string out = (dir_ / "camera.yaml").string();
  const std::string preview = (dir_ / "preview.png").string();
  args.insert(args.end(), {"--out", out, "--preview", preview});
  Proc cal(args);
  ASSERT_EQ(cal.wait_exit(120), 0) << cal.output();
  EXPECT_NE(cal.output().find("views 12 rms_px"), std::string::npos) << cal.output();
  EXPECT_NE(cal.output().find("coverage: "), std::string::npos) << cal.output();
  EXPECT_EQ(cv::imread(preview).size(), cv::Size(640, 360));
  EXPECT_NO_THROW((void)geometry::CameraCalibration::load(out));

  fs::create_directories(dir_ / "frames");
  fs::copy_file(dir_ / "view0.png", dir_ / "frames" / "0000.png");
  fs::copy_file(dir_ / "view1.png", dir_ / "frames" / "0001.png");
  const std::string good = daemon_config(out);
  Proc check({kDaemon, "--check-config", good});
  EXPECT_EQ(check.wait_exit(60), 0) << check.output();
  Proc run({kDaemon, "--config", good, "--run-for-frames", "2"});
  EXPECT_EQ(run.wait_exit(120), 0) << run.output();

  // The same run with a broken calibration file fails and names it.
  const std::string broken = write("broken.yaml", "%YAML:1.0\ncamera_matrix: 3\n");
  Proc bad({kDaemon, "--config", daemon_config(broken), "--run-for-frames", "2"});
  EXPECT_NE(bad.wait_exit(120), 0) << bad.output();
  EXPECT_NE(bad.output().find("broken.yaml"), std::string::npos) << bad.output();
}

TEST_F(CalibrateTool, BadInputIsNamed) {
  const std::string out = (dir_ / "camera.yaml").string();
  {
    const std::string junk = write("junk.png", "not an image");
    Proc p({kCli, "calibrate", "intrinsics", "--images", junk, "--out", out});
    EXPECT_EQ(p.wait_exit(60), 2);
    EXPECT_NE(p.output().find(junk + ": cannot read image"), std::string::npos) << p.output();
  }
  {
    const std::string grey = (dir_ / "grey.png").string();
    ASSERT_TRUE(cv::imwrite(grey, cv::Mat(360, 640, CV_8UC3, cv::Scalar(128, 128, 128))));
    const std::vector<std::string> views = write_board_views(2);
    Proc p({kCli, "calibrate", "intrinsics", "--images", views[0], grey, views[1], "--out", out});
    EXPECT_EQ(p.wait_exit(60), 2);
    EXPECT_NE(p.output().find("too few views: 2 of 3 frames show the 9x6 chessboard"),
              std::string::npos)
        << p.output();
    EXPECT_NE(p.output().find("no board found in: " + grey), std::string::npos) << p.output();
  }
  {
    Proc p({kCli, "calibrate", "intrinsics", "--images", "x.png", "--board", "7x7", "--out", out});
    EXPECT_EQ(p.wait_exit(60), 2);
    EXPECT_NE(p.output().find("board: got '7x7'"), std::string::npos) << p.output();
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace twinsight::calib
