// Helpers for the plot tests: counting pixels of a colour, temp folders.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace twinsight::plot::testing {

/// Pixels of `img` within `tol` (per channel) of `color`, inside `roi` (whole image if empty).
inline int count_color(const cv::Mat& img, const cv::Scalar& color, int tol = 40,
                       cv::Rect roi = {}) {
  if (roi.area() == 0) roi = cv::Rect(0, 0, img.cols, img.rows);
  int n = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const auto& p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - color[0]) <= tol && std::abs(p[1] - color[1]) <= tol &&
          std::abs(p[2] - color[2]) <= tol) {
        ++n;
      }
    }
  }
  return n;
}

/// A fresh empty folder for the running test, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("twinsight_plot_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace twinsight::plot::testing
