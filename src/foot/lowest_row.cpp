#include "twinsight/foot/lowest_row.hpp"

#include <algorithm>
#include <vector>

namespace twinsight::foot {
namespace {

int excess_green(const cv::Vec3b& p) { return 2 * p[1] - p[0] - p[2]; }
int brightness(const cv::Vec3b& p) { return std::max({p[0], p[1], p[2]}); }

}  // namespace

LowestRow find_lowest_row(const cv::Mat& bgr, const cv::Mat& robot, const cv::Mat& hidden, int row,
                          int lo, int hi, const LowestRowParams& p) {
  LowestRow out;
  constexpr int kSoleRows = 3;  // Sole level from the rows just above the window.
  const int top = row - p.rows_up, bottom = row + p.rows_down;
  if (top - kSoleRows < 0 || bottom + p.grass_below_rows + 1 >= bgr.rows || lo > hi) {
    out.status = LowestRowStatus::kOutOfWindow;
    return out;
  }
  // Sole level: the median excess green of the robot pixels above the window.
  std::vector<int> sole;
  for (int y = top - kSoleRows; y < top; ++y) {
    const auto* q = bgr.ptr<cv::Vec3b>(y);
    const auto* m = robot.ptr<std::uint8_t>(y);
    for (int c = std::max(0, lo); c <= std::min(bgr.cols - 1, hi); ++c) {
      if (m[c] != 0) sole.push_back(excess_green(q[c]));
    }
  }
  if (sole.size() < 3) return out;
  std::nth_element(sole.begin(), sole.begin() + static_cast<long>(sole.size() / 2), sole.end());
  const double sole_level = sole[sole.size() / 2];

  const int c0 = std::max(0, lo - p.span_margin_px);
  const int c1 = std::min(bgr.cols - 1, hi + p.span_margin_px);
  for (int y = bottom; y >= top; --y) {
    int count = 0;
    double sum = 0.0;
    const auto* q = bgr.ptr<cv::Vec3b>(y);
    const auto* h = hidden.empty() ? nullptr : hidden.ptr<std::uint8_t>(y);
    for (int c = c0; c <= c1; ++c) {
      if (h != nullptr && h[c] != 0) continue;
      // Local grass: two rows a little below, columns c +- grass_halfwidth_px.
      double grass = 0.0, grass_bright = 0.0;
      int n = 0;
      for (int yy = y + p.grass_below_rows; yy <= y + p.grass_below_rows + 1; ++yy) {
        const auto* g = bgr.ptr<cv::Vec3b>(yy);
        for (int d = std::max(0, c - p.grass_halfwidth_px);
             d <= std::min(bgr.cols - 1, c + p.grass_halfwidth_px); ++d, ++n) {
          grass += excess_green(g[d]);
          grass_bright += brightness(g[d]);
        }
      }
      grass /= n;
      grass_bright /= n;
      const double contrast = grass - sole_level;
      if (contrast < p.min_contrast) continue;
      if (brightness(q[c]) > grass_bright + p.line_margin) continue;  // A (white) line.
      if ((grass - excess_green(q[c])) / contrast >= p.sole_fraction) {
        ++count;
        sum += c;
      }
    }
    if (count > 0) {
      out.status = LowestRowStatus::kFound;
      out.row = y;
      out.u = sum / count;
      out.pixels = count;
      return out;
    }
  }
  return out;
}

}  // namespace twinsight::foot
