#include "twinsight/eval/foot_replay.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "twinsight/eval/robot_frames_csv.hpp"

namespace twinsight::eval {
namespace {

namespace fs = std::filesystem;

// A noisy field with dark robots (body, two legs), given as (centre u, lowest row v).
cv::Mat frame_with_robots(const std::vector<std::pair<int, int>>& robots) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(40, 150, 45));
  cv::Mat noise(img.size(), CV_8UC3);
  cv::theRNG().state = 3;
  cv::randn(noise, 0, 6);
  img += noise;
  for (const auto& [cx, bottom_v] : robots) {
    const int top_v = bottom_v - 130;
    cv::rectangle(img, cv::Point(cx - 20, top_v), cv::Point(cx + 20, top_v + 65),
                  cv::Scalar(60, 60, 60), cv::FILLED);
    cv::rectangle(img, cv::Point(cx - 16, top_v + 65), cv::Point(cx - 6, bottom_v),
                  cv::Scalar(30, 30, 30), cv::FILLED);
    cv::rectangle(img, cv::Point(cx + 6, top_v + 65), cv::Point(cx + 16, bottom_v),
                  cv::Scalar(30, 30, 30), cv::FILLED);
  }
  return img;
}

RobotFrame detected(int frame, int id, cv::Point2f true_foot, cv::Rect2f box) {
  RobotFrame f;
  f.frame = frame;
  f.robot_id = id;
  f.state = RobotFrameState::kUnlabelled;
  f.visible_fraction = 1.0;
  f.true_foot_px = true_foot;
  f.box = box;
  f.foot_status = FootStatus::kSegmented;
  f.foot_px = true_foot;
  f.foot_error_px = 0.0;
  f.counted = true;
  return f;
}

class FootReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("twinsight_foot_replay_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "seq" / "frames");
    std::ofstream f(dir_ / "seq" / "frames.csv");
    f << "frame,stamp_ns,observer_x_m,observer_y_m,observer_heading_rad,cam_height_m,"
         "cam_pitch_rad,cam_roll_rad\n";
    for (int i = 0; i < 3; ++i) f << i << ',' << i * 33333333 << ",0,0,0,0.6,0.5,0\n";
    frames_ = {frame_with_robots({{320, 330}}), frame_with_robots({}),
               frame_with_robots({{250, 340}, {420, 300}})};
    for (int i = 0; i < 3; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", i);
      ASSERT_TRUE(cv::imwrite((dir_ / "seq" / "frames" / name).string(), frames_[i]));
    }
    // The eval's own writer makes the input, so the reader follows its format.
    Table1 t;
    RobotFrame missed;
    missed.frame = 1;
    missed.robot_id = 2;
    missed.state = RobotFrameState::kMissed;
    RobotFrame hidden = detected(1, 3, {100, 200}, {80, 100, 40, 100});
    hidden.visible_fraction = 0.4;  // Matched, but under 50 % visible: not counted.
    hidden.counted = false;
    t.robot_frames = {detected(0, 1, {320, 330}, {296, 196, 48, 134}), missed, hidden,
                      detected(2, 1, {250, 340}, {226, 206, 48, 134}),
                      detected(2, 2, {420, 300}, {396, 166, 48, 140})};
    ASSERT_TRUE(write_robot_frames_csv(t, (dir_ / "robot_frames.csv").string()).is_ok());
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::vector<cv::Mat> frames_;
};

TEST_F(FootReplayTest, ReadsTheDetectedRowsOfTheEvalsFile) {
  const std::vector<FootBox> boxes = read_foot_boxes((dir_ / "robot_frames.csv").string());
  ASSERT_EQ(boxes.size(), 4U);  // The missed robot has no box.
  EXPECT_TRUE(boxes[0].counted);
  EXPECT_EQ(boxes[1].robot_id, 3);
  EXPECT_FALSE(boxes[1].counted);
  EXPECT_EQ(boxes[2].frame, 2);
  EXPECT_EQ(boxes[3].robot_id, 2);
  EXPECT_FLOAT_EQ(boxes[3].box.height, 140.0F);
  EXPECT_FLOAT_EQ(boxes[3].true_foot_px.y, 300.0F);
}

TEST_F(FootReplayTest, GivesWhatTheFootStageGivesFrameByFrame) {
  const dataset::Sequence seq = dataset::load_sequence((dir_ / "seq").string());
  const std::vector<FootBox> boxes = read_foot_boxes((dir_ / "robot_frames.csv").string());
  const FootReplay r = replay_foot(seq, boxes, foot::FootConfig{});
  ASSERT_EQ(r.rows.size(), 4U);
  EXPECT_EQ(r.counted, 3);  // Robot 3 of frame 1 is refined but not counted.
  // The same detector fed the same frames in order, each box with its frame's others.
  foot::FootDetector det;
  int ok = 0;
  for (int i = 0, k = 0; i < 3; ++i) {
    det.observe_frame(frames_[i]);
    std::vector<cv::Rect2f> others;
    for (const FootBox& b : boxes) {
      if (b.frame == i) others.push_back(b.box);
    }
    for (const cv::Rect2f& box : others) {
      Observation obs;
      obs.box = box;
      const FootStatus st = det.refine(frames_[i], obs, others);
      const FootReplayRow& row = r.rows[static_cast<std::size_t>(k++)];
      EXPECT_EQ(row.status, st);
      EXPECT_FLOAT_EQ(row.foot_px.x, obs.foot_px.x);
      EXPECT_FLOAT_EQ(row.foot_px.y, obs.foot_px.y);
      ok += row.in.counted && row.error_px <= 8.0 ? 1 : 0;
    }
  }
  EXPECT_EQ(r.ok, ok);
  EXPECT_EQ(r.ok, 3);  // The drawn feet are found.
  EXPECT_DOUBLE_EQ(r.rate(), 1.0);
  std::ostringstream csv;
  write_foot_replay_csv(r, csv);
  const std::string text = csv.str();
  EXPECT_EQ(text.rfind("frame,robot_id,visible_fraction,", 0), 0U);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
}

TEST_F(FootReplayTest, BadInputNamesTheFile) {
  const dataset::Sequence seq = dataset::load_sequence((dir_ / "seq").string());
  const std::vector<FootBox> boxes = read_foot_boxes((dir_ / "robot_frames.csv").string());
  fs::remove(dir_ / "seq" / "frames" / "000002.png");
  try {
    (void)replay_foot(seq, boxes, foot::FootConfig{});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("000002.png"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ / "cut.csv") << "frame,robot_id\n0,1\n";
  try {
    (void)read_foot_boxes((dir_ / "cut.csv").string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("box_x_px"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twinsight::eval
