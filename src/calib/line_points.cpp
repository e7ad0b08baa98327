#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "twinsight/calib/extrinsics.hpp"

namespace twinsight::calib {
namespace {

/// Per-pixel classes of the frame: the darkest channel (white lines are bright in all
/// three, the carpet is dark in red and blue) and whether the pixel is carpet green.
struct Classes {
  cv::Mat1b min_channel;
  cv::Mat1b green;
  double white_threshold = 0.0;  ///< min_channel above it: white.
};

Classes classify(const cv::Mat& bgr) {
  Classes c;
  c.min_channel.create(bgr.size());
  c.green.create(bgr.size());
  cv::Mat smooth;  // green is judged on 5x5 means: sensor noise on grey walls is not green
  cv::blur(bgr, smooth, cv::Size(5, 5));
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      c.min_channel(v, u) = std::min({p[0], p[1], p[2]});
      const cv::Vec3b m = smooth.at<cv::Vec3b>(v, u);
      const int g = m[1];
      c.green(v, u) = g > 25 && 4 * g > 5 * std::max(m[0], m[2]) + 20 ? 255 : 0;
    }
  }
  // White: darker channel brighter than the carpet's green channel (its median over the
  // carpet), which the painted lines are in every light and the carpet's grain is not.
  std::vector<std::uint8_t> greens;
  for (int v = 0; v < bgr.rows; v += 2) {
    for (int u = 0; u < bgr.cols; u += 2) {
      if (c.green(v, u) != 0) greens.push_back(bgr.at<cv::Vec3b>(v, u)[1]);
    }
  }
  if (!greens.empty()) {
    std::nth_element(greens.begin(), greens.begin() + static_cast<long>(greens.size() / 2),
                     greens.end());
    c.white_threshold = greens[greens.size() / 2];
  } else {
    c.white_threshold = 255.0;  // no carpet: no lines
  }
  return c;
}

/// Where the darkest channel crosses the threshold between a sample `out` (below) and its
/// neighbour `in` (above), as a fraction of the step from out to in.
double crossing(double out, double in, double threshold) {
  return in > out ? std::clamp((threshold - out) / (in - out), 0.0, 1.0) : 0.5;
}

/// Scans one line of pixels (a row or a column, `at(i)` the pixel index i along it) and
/// emits the centre of every white run of at most max_run pixels bounded by green within 3
/// pixels on both sides.
template <typename At, typename Emit>
void scan(int n, const Classes& c, int max_run, At at, Emit emit) {
  const double t = c.white_threshold;
  auto white = [&](int i) { return c.min_channel(at(i)) > t && c.green(at(i)) == 0; };
  auto green_within = [&](int from, int step) {
    for (int k = 0; k < 3; ++k) {
      const int i = from + k * step;
      if (i < 0 || i >= n) return false;
      if (c.green(at(i)) != 0) return true;
    }
    return false;
  };
  int i = 1;
  while (i < n - 1) {
    if (!white(i)) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < n && white(j + 1)) ++j;
    if (j - i + 1 <= max_run && j + 1 < n && green_within(i - 1, -1) && green_within(j + 1, 1)) {
      const double a = i - 1 + crossing(c.min_channel(at(i - 1)), c.min_channel(at(i)), t);
      const double b = j + 1 - crossing(c.min_channel(at(j + 1)), c.min_channel(at(j)), t);
      emit(0.5 * (a + b));
    }
    i = j + 1;
  }
}

}  // namespace

std::vector<cv::Point2f> find_line_points(const cv::Mat& bgr, int max_run_px) {
  std::vector<cv::Point2f> points;
  if (bgr.empty() || bgr.type() != CV_8UC3) return points;
  const Classes c = classify(bgr);
  for (int v = 0; v < bgr.rows; ++v) {
    scan(bgr.cols, c, max_run_px, [v](int i) { return cv::Point(i, v); },
         [&](double u) { points.emplace_back(static_cast<float>(u), static_cast<float>(v)); });
  }
  for (int u = 0; u < bgr.cols; ++u) {
    scan(bgr.rows, c, max_run_px, [u](int i) { return cv::Point(u, i); },
         [&](double v) { points.emplace_back(static_cast<float>(u), static_cast<float>(v)); });
  }
  return points;
}

}  // namespace twinsight::calib
