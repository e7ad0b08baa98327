// `twinsight detect`, black-box: several images after one --image, the warning when
// --min-h is below what the model scans, and --eval LABELS.csv on labelled photos
// (sim renders at 320x180, labels from their gt.csv) with ignore boxes honoured.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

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
  Proc p({TWINSIGHT_CLI_PATH, "detect", "--image", a, b, "--min-h", "30", "--upscale", "none"});
  EXPECT_EQ(p.wait_exit(60), 0) << p.output();
  EXPECT_NE(p.output().find("detect: 2 frames"), std::string::npos) << p.output();
  // The shipped model's window is 64 px high: it scans from 0.8 x 64 = 51.2 px ...
  EXPECT_NE(p.output().find("twinsight detect: warning: --min-h 30 is below the smallest window "
                            "height the model scans (0.8 x its 64 px window): using 51.2 px"),
            std::string::npos)
      << p.output();
  // ... and with the upscaled octave (the default) from 0.4 x 64 = 25.6 px.
  Proc u({TWINSIGHT_CLI_PATH, "detect", "--image", a, "--min-h", "20", "--quiet"});
  EXPECT_EQ(u.wait_exit(60), 0) << u.output();
  EXPECT_NE(u.output().find("warning: --min-h 20 is below the smallest window height the model "
                            "scans (0.4 x its 64 px window): using 25.6 px"),
            std::string::npos)
      << u.output();
  Proc q({TWINSIGHT_CLI_PATH, "detect", "--image", a, "--image", b, "--quiet"});
  EXPECT_EQ(q.wait_exit(60), 0) << q.output();
  EXPECT_NE(q.output().find("detect: 2 frames"), std::string::npos) << q.output();
  EXPECT_EQ(q.output().find("warning"), std::string::npos) << q.output();
  // Photos: robots from 24 px boxes (24 x 64 / 52 = 29.5 px windows) unless --min-h is given.
  EXPECT_NE(q.output().find("photos: smallest window 29.5 px"), std::string::npos) << q.output();
}

// The value of "key N" in `twinsight detect --eval` output; -1 when absent.
double value_of(const std::string& out, const std::string& key) {
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + " ", 0) == 0) return std::stod(line.substr(key.size() + 1));
  }
  return -1.0;
}

// CSV labels of a sim sequence's frames with images, from gt.csv: fallen -> fallen,
// visible >= 0.5 -> `robot_label`, visible in (0, 0.5) -> ignore.
std::string labels_of(const std::string& seq, const std::vector<int>& frames,
                      const std::string& robot_label) {
  std::ifstream gt(seq + "/gt.csv");
  std::string line;
  std::getline(gt, line);  // header
  std::ostringstream csv;
  csv << "image_path,x,y,w,h,label\n";
  for (const int f : frames) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d.png", f);
    csv << name << ",0,0,0,0,\n";  // listed even when it holds no robot
  }
  while (std::getline(gt, line)) {
    std::vector<std::string> c;
    std::istringstream row(line);
    for (std::string v; std::getline(row, v, ',');) c.push_back(v);
    const int f = std::stoi(c[0]);
    const double visible = std::stod(c[2]);
    if (visible <= 0.0 || std::find(frames.begin(), frames.end(), f) == frames.end()) continue;
    const char* label = c[13] == "1" ? "fallen" : visible >= 0.5 ? robot_label.c_str() : "ignore";
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d.png", f);
    csv << name << ',' << c[3] << ',' << c[4] << ',' << c[5] << ',' << c[6] << ',' << label << '\n';
  }
  return csv.str();
}

TEST_F(DetectCliBlackbox, EvalScoresLabelledPhotosAndHonoursIgnoreBoxes) {
  const std::string seq = (dir_ / "seq").string();
  Proc sim({TWINSIGHT_CLI_PATH, "sim", "--random", "--seed", "200401", "--frames", "6", "--every",
            "2", "--size", "320x180", "--out", seq});
  ASSERT_EQ(sim.wait_exit(180), 0) << sim.output();
  std::ofstream(seq + "/labels.csv") << labels_of(seq, {0, 2, 4}, "robot");
  std::ofstream(seq + "/ignored.csv") << labels_of(seq, {0, 2, 4}, "ignore");
  Proc e({TWINSIGHT_CLI_PATH, "detect", "--eval", seq + "/labels.csv", "--quiet"});
  ASSERT_EQ(e.wait_exit(120), 0) << e.output();
  EXPECT_EQ(value_of(e.output(), "photos"), 3) << e.output();
  const double robots = value_of(e.output(), "robots");
  const double detected = value_of(e.output(), "detected");
  EXPECT_GT(robots, 0) << e.output();
  EXPECT_GT(detected, 0) << e.output();
  EXPECT_GE(value_of(e.output(), "ap_iou50"), 0.0) << e.output();
  EXPECT_GE(value_of(e.output(), "recall_h40_80"), 0.0) << e.output();
  // Every robot box an ignore box: nothing to find, the hits become ignored, no new false positive.
  Proc i({TWINSIGHT_CLI_PATH, "detect", "--eval", seq + "/ignored.csv", "--quiet"});
  ASSERT_EQ(i.wait_exit(120), 0) << i.output();
  EXPECT_EQ(value_of(i.output(), "robots"), 0) << i.output();
  EXPECT_EQ(value_of(i.output(), "detected"), 0) << i.output();
  EXPECT_GE(value_of(i.output(), "ignored_detections"),
            detected + value_of(e.output(), "ignored_detections"))
      << i.output();
  EXPECT_LE(value_of(i.output(), "false_positives"), value_of(e.output(), "false_positives"))
      << i.output();
}

TEST_F(DetectCliBlackbox, EvalNamesAnUnreadablePhotoAndFails) {
  const std::string csv = write("labels.csv", "image_path,x,y,w,h,label\nmissing.png,1,2,30,60,robot\n");
  Proc e({TWINSIGHT_CLI_PATH, "detect", "--eval", csv, "--quiet"});
  EXPECT_EQ(e.wait_exit(60), 1) << e.output();
  EXPECT_NE(e.output().find("missing.png: cannot read image"), std::string::npos) << e.output();
  EXPECT_EQ(value_of(e.output(), "unreadable_photos"), 1) << e.output();
  Proc both({TWINSIGHT_CLI_PATH, "detect", "--eval", csv, "--data", dir_.string()});
  EXPECT_EQ(both.wait_exit(60), 2) << both.output();
}

}  // namespace
}  // namespace twinsight::blackbox
