#include "twinsight/sim/raster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace twinsight::sim {

void RenderTarget::reset(int width_px, int height_px) {
  if (color.cols != width_px || color.rows != height_px) {
    color.create(height_px, width_px);
    depth.create(height_px, width_px);
    id.create(height_px, width_px);
  }
  color.setTo(cv::Scalar::all(0));
  depth.setTo(std::numeric_limits<float>::infinity());
  id.setTo(0);
}

namespace {

inline float edge(float ax, float ay, float bx, float by, float px, float py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Calls fn(x, y, w0, w1, w2) for every pixel centre inside the triangle, with
// barycentric weights normalised to sum 1. Clips to [0, w) x [0, h).
template <typename Fn>
void scan(int w, int h, ScreenVertex a, ScreenVertex b, ScreenVertex c, Fn&& fn) {
  float area = edge(a.u_px, a.v_px, b.u_px, b.v_px, c.u_px, c.v_px);
  if (std::abs(area) < 1e-6F) return;
  const bool swapped = area < 0;
  if (swapped) {
    std::swap(b, c);
    area = -area;
  }
  // Pixel centres at integer coordinates (OpenCV's convention).
  const float fx0 = std::max(0.0F, std::ceil(std::min({a.u_px, b.u_px, c.u_px})));
  const float fx1 =
      std::min(static_cast<float>(w - 1), std::floor(std::max({a.u_px, b.u_px, c.u_px})));
  const float fy0 = std::max(0.0F, std::ceil(std::min({a.v_px, b.v_px, c.v_px})));
  const float fy1 =
      std::min(static_cast<float>(h - 1), std::floor(std::max({a.v_px, b.v_px, c.v_px})));
  if (fx0 > fx1 || fy0 > fy1) return;
  const int x0 = static_cast<int>(fx0), x1 = static_cast<int>(fx1);
  const int y0 = static_cast<int>(fy0), y1 = static_cast<int>(fy1);
  if (x0 > x1 || y0 > y1) return;
  const float inv = 1.0F / area;
  // Edge function increments.
  const float e0dx = -(c.v_px - b.v_px), e1dx = -(a.v_px - c.v_px), e2dx = -(b.v_px - a.v_px);
  // Top-left rule bias: exclude pixels exactly on right/bottom edges.
  auto bias = [](const ScreenVertex& p, const ScreenVertex& q) {
    const float dy = q.v_px - p.v_px, dx = q.u_px - p.u_px;
    const bool top_left = (dy < 0) || (dy == 0 && dx > 0);
    return top_left ? 0.0F : -1e-7F;
  };
  const float b0 = bias(b, c), b1 = bias(c, a), b2 = bias(a, b);
  const std::array<float, 3> dx{e0dx, e1dx, e2dx};
  const std::array<float, 3> bs{b0, b1, b2};
  const float px0 = static_cast<float>(x0);
  for (int y = y0; y <= y1; ++y) {
    const auto py = static_cast<float>(y);
    std::array<float, 3> e{edge(b.u_px, b.v_px, c.u_px, c.v_px, px0, py),
                           edge(c.u_px, c.v_px, a.u_px, a.v_px, px0, py),
                           edge(a.u_px, a.v_px, b.u_px, b.v_px, px0, py)};
    // Span where every edge function is >= 0 (each is linear in x), widened by
    // one pixel; the exact test below decides the pixels at its ends.
    float lo = 0.0F, hi = static_cast<float>(x1 - x0);
    for (int i = 0; i < 3; ++i) {
      if (dx[i] > 0) {
        lo = std::max(lo, -e[i] / dx[i] - 1.0F);
      } else if (dx[i] < 0) {
        hi = std::min(hi, e[i] / -dx[i] + 1.0F);
      } else if (e[i] + bs[i] < 0) {
        lo = hi + 1.0F;
      }
    }
    if (lo > hi) continue;
    const int xs = static_cast<int>(std::ceil(lo)), xe = static_cast<int>(std::floor(hi));
    for (int i = 0; i < 3; ++i) e[i] += dx[i] * static_cast<float>(xs);
    for (int x = x0 + xs; x <= x0 + xe; ++x) {
      if (e[0] + b0 >= 0 && e[1] + b1 >= 0 && e[2] + b2 >= 0) {
        // Weights in the caller's vertex order.
        if (swapped) {
          fn(x, y, e[0] * inv, e[2] * inv, e[1] * inv);
        } else {
          fn(x, y, e[0] * inv, e[1] * inv, e[2] * inv);
        }
      }
      e[0] += dx[0];
      e[1] += dx[1];
      e[2] += dx[2];
    }
  }
}

}  // namespace

void draw_triangle(RenderTarget& t, const ScreenVertex& a, const ScreenVertex& b,
                   const ScreenVertex& c, const cv::Vec3b& bgr, std::uint8_t id) {
  scan(t.color.cols, t.color.rows, a, b, c, [&](int x, int y, float w0, float w1, float w2) {
    // Perspective-correct depth: interpolate 1/z.
    const float iz = w0 / a.depth_m + w1 / b.depth_m + w2 / c.depth_m;
    const float z = 1.0F / iz;
    float& d = t.depth(y, x);
    if (z < d) {
      d = z;
      t.color(y, x) = bgr;
      t.id(y, x) = id;
    }
  });
}

void shade_triangle(RenderTarget& t, const ScreenVertex& a, const ScreenVertex& b,
                    const ScreenVertex& c, float da, float db, float dc) {
  scan(t.color.cols, t.color.rows, a, b, c, [&](int x, int y, float w0, float w1, float w2) {
    const float iz = w0 / a.depth_m + w1 / b.depth_m + w2 / c.depth_m;
    const float z = 1.0F / iz;
    if (t.depth(y, x) < z * 0.97F) return;  // something stands in front
    float dark = w0 * da + w1 * db + w2 * dc;
    dark = std::clamp(dark, 0.0F, 1.0F);
    cv::Vec3b& p = t.color(y, x);
    const float k = 1.0F - dark;
    p = cv::Vec3b(static_cast<std::uint8_t>(p[0] * k), static_cast<std::uint8_t>(p[1] * k),
                  static_cast<std::uint8_t>(p[2] * k));
  });
}

void cover_triangle(cv::Mat1b& mask, cv::Point origin, const ScreenVertex& a, const ScreenVertex& b,
                    const ScreenVertex& c) {
  const auto ox = static_cast<float>(origin.x), oy = static_cast<float>(origin.y);
  const ScreenVertex sa{a.u_px - ox, a.v_px - oy, a.depth_m};
  const ScreenVertex sb{b.u_px - ox, b.v_px - oy, b.depth_m};
  const ScreenVertex sc{c.u_px - ox, c.v_px - oy, c.depth_m};
  scan(mask.cols, mask.rows, sa, sb, sc,
       [&](int x, int y, float, float, float) { mask(y, x) = 255; });
}

}  // namespace twinsight::sim
