// A small software rasteriser: flat-coloured triangles with a z-buffer and an
// ID buffer, plus coverage-only drawing (a robot's unoccluded mask). No threads;
// pure functions over caller-owned buffers (thread-compatible).
#pragma once
#include <cstdint>
#include <opencv2/core.hpp>

namespace twinsight::sim {

/// Object ids written to the ID buffer: 0 = ground/background, 1..kMaxRobots =
/// robot slot + 1, then the other dynamic objects.
constexpr std::uint8_t kIdNone = 0;
constexpr std::uint8_t kIdReferee = 250;
constexpr std::uint8_t kIdBall = 251;
constexpr std::uint8_t kIdClutter = 252;

struct RenderTarget {
  cv::Mat3b color;  ///< BGR.
  cv::Mat1f depth;  ///< Camera z, metres; +inf where nothing was drawn.
  cv::Mat1b id;     ///< Object id per pixel.
  void reset(int width_px, int height_px);
};

struct ScreenVertex {
  float u_px, v_px;  ///< Distorted pixel position.
  float depth_m;     ///< Camera z (> 0).
};

/// Twice the signed screen area of a triangle (u right, v down). A triangle
/// wound counter-clockwise seen from outside (STL convention) faces the camera
/// when this is negative.
inline float screen_area2(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
  return (b.u_px - a.u_px) * (c.v_px - a.v_px) - (b.v_px - a.v_px) * (c.u_px - a.u_px);
}

/// Fills a triangle (pixel centres at integer coordinates as in OpenCV, top-left rule): depth test
/// against target.depth, writes colour, depth and id.
void draw_triangle(RenderTarget& target, const ScreenVertex& a, const ScreenVertex& b,
                   const ScreenVertex& c, const cv::Vec3b& bgr, std::uint8_t id);

/// Multiplies the colour of pixels inside the triangle whose depth is beyond
/// `min_depth_factor` of the triangle depth (i.e. the surface it lies on) by
/// (1 - darkness), darkness interpolated from the vertices' values (0..1).
void shade_triangle(RenderTarget& target, const ScreenVertex& a, const ScreenVertex& b,
                    const ScreenVertex& c, float dark_a, float dark_b, float dark_c);

/// Marks the triangle's pixels in `mask` (255) without depth, with (u, v)
/// shifted by -origin (mask may extend beyond the image).
void cover_triangle(cv::Mat1b& mask, cv::Point origin, const ScreenVertex& a, const ScreenVertex& b,
                    const ScreenVertex& c);

}  // namespace twinsight::sim
