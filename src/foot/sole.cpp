#include "twinsight/foot/sole.hpp"

#include <algorithm>
#include <cmath>

namespace twinsight::foot {
namespace {

int brightness(const cv::Vec3b& p) { return std::max({p[0], p[1], p[2]}); }

}  // namespace

double chroma(const cv::Vec3b& p) {
  return (2.0 * p[1] - p[0] - p[2]) / (1.0 + p[0] + p[1] + p[2]);
}

GrassLevel grass_level(const cv::Mat& bgr, const cv::Mat& green, const cv::Mat& hidden, int step) {
  GrassLevel g;
  step = std::max(1, step);
  double sum_chroma = 0.0, sum_bright = 0.0;
  for (int y = 0; y < bgr.rows; y += step) {
    const auto* q = bgr.ptr<cv::Vec3b>(y);
    const auto* m = green.ptr<std::uint8_t>(y);
    const auto* h = hidden.empty() ? nullptr : hidden.ptr<std::uint8_t>(y);
    for (int c = 0; c < bgr.cols; c += step) {
      if (m[c] == 0 || (h != nullptr && h[c] != 0)) continue;
      sum_chroma += chroma(q[c]);
      sum_bright += brightness(q[c]);
      ++g.pixels;
    }
  }
  if (g.pixels > 0) {
    g.chroma = sum_chroma / g.pixels;
    g.brightness = sum_bright / g.pixels;
  }
  return g;
}

bool is_sole_pixel(const cv::Vec3b& p, const GrassLevel& g, const SoleParams& params) {
  return chroma(p) < params.chroma_fraction * g.chroma &&
         brightness(p) < params.dark_fraction * g.brightness;
}

SoleRow find_sole_row(const cv::Mat& bgr, const cv::Mat& hidden, const cv::Rect& window,
                      const GrassLevel& grass, double box_height_px, const SoleParams& params) {
  SoleRow out;
  const cv::Rect w = window & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (grass.pixels == 0 || grass.chroma <= 0.0 || w.width < 1 || w.height < 1) return out;
  const int need = std::max(2, static_cast<int>(std::lround(params.min_row_fraction * w.width)));
  const int thick = std::max(1, static_cast<int>(std::lround(params.thick_fraction * box_height_px)));
  // Bottom up; `run` counts consecutive rows (upwards) with at least `need`
  // sole pixels: once it reaches `thick`, the row `thick - 1` below the
  // current one is the lowest row of a thick enough block.
  int run = 0;
  for (int y = w.br().y - 1; y >= w.y; --y) {
    const auto* q = bgr.ptr<cv::Vec3b>(y);
    const auto* h = hidden.empty() ? nullptr : hidden.ptr<std::uint8_t>(y);
    int n = 0;
    for (int c = w.x; c < w.br().x; ++c) {
      if (h != nullptr && h[c] != 0) continue;
      if (is_sole_pixel(q[c], grass, params)) ++n;
    }
    run = n >= need ? run + 1 : 0;
    if (run < thick) continue;
    const int low = y + thick - 1;
    const auto* lq = bgr.ptr<cv::Vec3b>(low);
    const auto* lh = hidden.empty() ? nullptr : hidden.ptr<std::uint8_t>(low);
    double sum = 0.0;
    int k = 0;
    for (int c = w.x; c < w.br().x; ++c) {
      if (lh != nullptr && lh[c] != 0) continue;
      if (is_sole_pixel(lq[c], grass, params)) {
        sum += c;
        ++k;
      }
    }
    out.status = SoleStatus::kFound;
    out.row = low;
    out.u = sum / std::max(1, k);
    out.pixels = k;
    return out;
  }
  return out;
}

}  // namespace twinsight::foot
