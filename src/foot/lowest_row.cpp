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
  if (top - kSoleRows < 0 || bottom + p.grass_below_rows + 1 >= bgr.rows) {
    out.status = LowestRowStatus::kOutOfWindow;
    return out;
  }
  if (lo > hi) return out;  // No sole columns: kNoSole.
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

  // Per-row prefix sums of excess green and brightness over the grass rows
  // (rows top + grass_below_rows .. bottom + grass_below_rows + 1), so each
  // pixel's local grass level is two differences, not a window walk.
  const int g0 = top + p.grass_below_rows, g1 = bottom + p.grass_below_rows + 1;
  const auto cols = static_cast<std::size_t>(bgr.cols) + 1;
  std::vector<int> exg_sum(static_cast<std::size_t>(g1 - g0 + 1) * cols, 0);
  std::vector<int> bright_sum(exg_sum.size(), 0);
  for (int y = g0; y <= g1; ++y) {
    const auto* g = bgr.ptr<cv::Vec3b>(y);
    int* e = exg_sum.data() + static_cast<std::size_t>(y - g0) * cols;
    int* b = bright_sum.data() + static_cast<std::size_t>(y - g0) * cols;
    for (int c = 0; c < bgr.cols; ++c) {
      e[c + 1] = e[c] + excess_green(g[c]);
      b[c + 1] = b[c] + brightness(g[c]);
    }
  }
  // Sum over grass rows y + grass_below_rows and the next one, columns [d0, d1].
  const auto window = [&](const std::vector<int>& sums, int y, int d0, int d1) {
    const int* a = sums.data() + static_cast<std::size_t>(y + p.grass_below_rows - g0) * cols;
    const int* b = a + cols;
    return a[d1 + 1] - a[d0] + b[d1 + 1] - b[d0];
  };

  const int c0 = std::max(0, lo - p.span_margin_px);
  const int c1 = std::min(bgr.cols - 1, hi + p.span_margin_px);
  for (int y = bottom; y >= top; --y) {
    int count = 0;
    double sum = 0.0;
    const auto* q = bgr.ptr<cv::Vec3b>(y);
    const auto* h = hidden.empty() ? nullptr : hidden.ptr<std::uint8_t>(y);
    for (int c = c0; c <= c1; ++c) {
      if (h != nullptr && h[c] != 0) continue;
      // Local grass: the two grass rows, columns c +- grass_halfwidth_px.
      const int d0 = std::max(0, c - p.grass_halfwidth_px);
      const int d1 = std::min(bgr.cols - 1, c + p.grass_halfwidth_px);
      const double n = 2.0 * (d1 - d0 + 1);
      const double grass = window(exg_sum, y, d0, d1) / n;
      const double grass_bright = window(bright_sum, y, d0, d1) / n;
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
