#include "twinsight/detect/labels.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

namespace twinsight::detect {
namespace {

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("twinsight_det_labels_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

TEST(LabelsTest, ReadsCsvWithLabelsAndRobotFreeImages) {
  const auto d = temp_dir();
  std::ofstream(d / "labels.csv") << "image_path,x,y,w,h,label\n"
                                     "img/a.png,10,20,30,60,robot\n"
                                     "img/a.png,100,50,80,30,fallen\n"
                                     "img/b.png,0,0,0,0,\n";
  const auto v = load_csv_labels((d / "labels.csv").string());
  ASSERT_EQ(v.size(), 2U);
  EXPECT_EQ(v[0].path, (d / "img/a.png").string());
  ASSERT_EQ(v[0].robots.size(), 2U);
  EXPECT_EQ(v[0].robots[0].box, cv::Rect2f(10, 20, 30, 60));
  EXPECT_EQ(v[0].robots[0].label, BoxLabel::kRobot);
  EXPECT_EQ(v[0].robots[1].label, BoxLabel::kFallen);
  EXPECT_TRUE(v[1].robots.empty());
  std::ofstream(d / "bad.csv") << "image_path,x,y,w,h,label\nimg/a.png,1,2,3,4,dog\n";
  EXPECT_THROW(load_csv_labels((d / "bad.csv").string()), std::runtime_error);
  std::ofstream(d / "cols.csv") << "path,x,y\n";
  EXPECT_THROW(load_csv_labels((d / "cols.csv").string()), std::runtime_error);
  std::filesystem::remove_all(d);
}

TEST(LabelsTest, IgnoreBoxesAreReadAndCarryNoHeadingLabel) {
  const auto d = temp_dir();
  std::ofstream(d / "labels.csv") << "image_path,x,y,w,h,label,rel_heading_rad\n"
                                     "img/a.png,10,20,30,60,robot,0.5\n"
                                     "img/a.png,200,40,90,120,ignore,1.0\n"
                                     "img/b.png,5,5,20,40,ignore,\n";
  const auto v = load_csv_labels((d / "labels.csv").string());
  ASSERT_EQ(v.size(), 2U);
  ASSERT_EQ(v[0].robots.size(), 2U);
  EXPECT_EQ(v[0].robots[0].label, BoxLabel::kRobot);
  EXPECT_EQ(v[0].robots[1].label, BoxLabel::kIgnore);
  EXPECT_EQ(v[0].robots[1].box, cv::Rect2f(200, 40, 90, 120));
  ASSERT_EQ(v[1].robots.size(), 1U);
  EXPECT_EQ(v[1].robots[0].label, BoxLabel::kIgnore);
  const auto h = load_csv_heading_labels((d / "labels.csv").string());
  ASSERT_EQ(h.size(), 1U);  // the ignore row's heading is not a label
  EXPECT_DOUBLE_EQ(h[0].rel_heading_rad, 0.5);
  std::filesystem::remove_all(d);
}

TEST(LabelsTest, OverlapsIgnoreByEitherCentre) {
  const cv::Rect2f ignore(100, 100, 200, 200);                           // centre (200, 200)
  EXPECT_TRUE(overlaps_ignore(cv::Rect2f(110, 110, 20, 40), ignore));    // small, inside
  EXPECT_TRUE(overlaps_ignore(cv::Rect2f(0, 0, 400, 400), ignore));      // large, around
  EXPECT_TRUE(overlaps_ignore(cv::Rect2f(150, 150, 100, 100), ignore));  // same centre
  // Overlapping, but neither centre inside the other: still a negative.
  EXPECT_FALSE(overlaps_ignore(cv::Rect2f(280, 280, 60, 60), ignore));
  EXPECT_FALSE(overlaps_ignore(cv::Rect2f(400, 100, 50, 100), ignore));  // apart
}

TEST(LabelsTest, ReadsTorso21Annotations) {
  const auto d = temp_dir();
  std::ofstream(d / "annotations.yaml")
      << "images:\n"
         "  frame1.png:\n"
         "    width: 640\n"
         "    height: 480\n"
         "    annotations:\n"
         "    - {type: robot, in_image: true, concealed: false, blurred: false,\n"
         "       vector: [[50, 40], [20, 140]]}\n"
         "    - {type: ball, in_image: true, vector: [[1, 1], [5, 5]]}\n"
         "    - {type: robot, in_image: false}\n"
         "    - {type: robot, in_image: true, concealed: true, vector: [[200, 100], [260, 220]]}\n"
         "  frame2.png:\n"
         "    annotations: []\n";
  const auto v = load_torso21_labels((d / "annotations.yaml").string());
  ASSERT_EQ(v.size(), 2U);
  ASSERT_EQ(v[0].robots.size(), 2U);
  EXPECT_EQ(v[0].robots[0].box, cv::Rect2f(20, 40, 30, 100));
  EXPECT_DOUBLE_EQ(v[0].robots[0].visible_fraction, 1.0);
  EXPECT_DOUBLE_EQ(v[0].robots[1].visible_fraction, 0.5);
  EXPECT_EQ(v[0].robots[0].label, BoxLabel::kRobot);
  EXPECT_EQ(v[0].robots[1].label, BoxLabel::kIgnore);  // concealed: the CSV's ignore
  EXPECT_TRUE(v[1].robots.empty());
  std::ofstream(d / "bad.yaml") << "images:\n  a.png:\n    annotations:\n    - {type: robot, vector: [1, 2]}\n";
  EXPECT_THROW(load_torso21_labels((d / "bad.yaml").string()), std::runtime_error);
  std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace twinsight::detect
