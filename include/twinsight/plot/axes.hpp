// Chart frame shared by every chart kind: data ranges with "nice" ticks, the
// data -> pixel mapping, and drawing of background, grid, ticks, axis labels,
// title and a legend strip. OpenCV drawing only. Pure functions on the image
// passed in; thread-compatible.
#pragma once
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace twinsight::plot {

constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();

/// One axis of a chart. min/max NaN (kAuto) = taken from the data.
struct Axis {
  std::string label;  ///< With its unit, e.g. "distance (m)".
  double min = kAuto;
  double max = kAuto;
  bool include_zero = false;  ///< Auto range reaches down (or up) to 0.
  /// Categorical ticks (value, text); when non-empty they replace the numeric ticks.
  std::vector<std::pair<double, std::string>> ticks;
};

struct Range {
  double lo = 0.0, hi = 1.0;
};

/// Data range of an axis: explicit bounds where set, else the finite values'
/// extent (NaN and infinities skipped), widened to whole tick steps. An empty
/// or degenerate extent gives a unit-wide range around it ([0, 1] when empty).
Range axis_range(const Axis& axis, const std::vector<double>& values, int target_ticks = 6);

/// Tick step of 1, 2 or 5 times a power of ten giving about `target_ticks` ticks.
double nice_step(double span, int target_ticks);
/// Tick values (multiples of nice_step) inside [r.lo, r.hi].
std::vector<double> ticks_of(const Range& r, int target_ticks = 6);
/// Tick text with as many decimals as the step needs ("0.5", "10", "2.25").
std::string format_tick(double v, double step);

enum class LegendMark : std::uint8_t { kLine, kDot, kBox };

struct LegendEntry {
  std::string name;
  cv::Scalar color;
  LegendMark mark = LegendMark::kLine;
};

/// Pixel mapping of a drawn frame. y grows upwards in data, downwards in pixels.
struct Frame {
  cv::Rect plot_px;  ///< Inner plot area.
  Range x, y;
  [[nodiscard]] double px_x(double v) const;
  [[nodiscard]] double px_y(double v) const;
  [[nodiscard]] cv::Point to_px(double vx, double vy) const;
  [[nodiscard]] bool inside(double vx, double vy) const;  ///< Within the ranges (inclusive).
};

/// Fills `area` of `img` (8UC3) with the background and draws title, legend,
/// grid, ticks and axis labels; returns the mapping of the inner plot area.
Frame draw_frame(cv::Mat& img, const cv::Rect& area, const std::string& title, const Axis& x,
                 const Range& xr, const Axis& y, const Range& yr,
                 const std::vector<LegendEntry>& legend);

/// Text at `origin` (baseline-left), anti-aliased, `scale` of FONT_HERSHEY_SIMPLEX.
void put_text(cv::Mat& img, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& color, int thickness = 1);
/// Text width in pixels.
int text_width(const std::string& text, double scale, int thickness = 1);

/// Palette: distinguishable on white, colour-blind friendly (Okabe-Ito), BGR.
cv::Scalar palette(std::size_t i);
inline const cv::Scalar kBackground(255, 255, 255);
inline const cv::Scalar kInk(40, 40, 40);
inline const cv::Scalar kGrid(228, 228, 228);

}  // namespace twinsight::plot
