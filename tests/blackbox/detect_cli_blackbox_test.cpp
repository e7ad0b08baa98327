// `twinsight detect`, black-box: several images after one --image, and the warning when
// --min-h is below what the model scans.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "blackbox/dir_fixture.hpp"
#include "blackbox/proc.hpp"

namespace twinsight::blackbox {
namespace {

class DetectCliBlackbox : public DirFixture {
 protected:
  DetectCliBlackbox() : DirFixture("twinsight_detect_cli_") {}
};

TEST_F(DetectCliBlackbox, SeveralImagesAfterOneFlagAndTheMinHeightClampIsReported) {
  const std::string a = (dir_ / "a.png").string();
  const std::string b = (dir_ / "b.png").string();
  ASSERT_TRUE(cv::imwrite(a, cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 140, 40))));
  ASSERT_TRUE(cv::imwrite(b, cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90))));
  Proc p({TWINSIGHT_CLI_PATH, "detect", "--image", a, b, "--min-h", "30"});
  EXPECT_EQ(p.wait_exit(60), 0) << p.output();
  EXPECT_NE(p.output().find("detect: 2 frames"), std::string::npos) << p.output();
  // The shipped model's window is 64 px high: it scans from 0.8 x 64 = 51.2 px.
  EXPECT_NE(p.output().find("twinsight detect: warning: --min-h 30 is below the smallest window "
                            "height the model scans (0.8 x its 64 px window): using 51.2 px"),
            std::string::npos)
      << p.output();
  Proc q({TWINSIGHT_CLI_PATH, "detect", "--image", a, "--image", b, "--quiet"});
  EXPECT_EQ(q.wait_exit(60), 0) << q.output();
  EXPECT_NE(q.output().find("detect: 2 frames"), std::string::npos) << q.output();
  EXPECT_EQ(q.output().find("warning"), std::string::npos) << q.output();  // default 104 px
}

}  // namespace
}  // namespace twinsight::blackbox
