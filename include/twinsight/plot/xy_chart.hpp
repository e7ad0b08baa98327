// Line and scatter charts (x against y, several series, reference lines).
// Plain data + pure render functions; OpenCV drawing only; thread-compatible.
// Points with a NaN or infinite coordinate are skipped (and break a line);
// points outside explicit axis bounds are clipped.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "twinsight/plot/axes.hpp"

namespace twinsight::plot {

enum class SeriesKind : std::uint8_t { kLine, kScatter, kLineWithDots };

struct Series {
  std::string name;  ///< Legend text; empty = not in the legend.
  SeriesKind kind = SeriesKind::kLine;
  std::vector<double> x, y;  ///< Same length (extra values of the longer are ignored).
  cv::Scalar color = cv::Scalar(178, 114, 0);
  int thickness_px = 2;  ///< Line width.
  int dot_radius_px = 2;
};

enum class RefLineKind : std::uint8_t { kVertical, kHorizontal };

/// A labelled reference line (a tolerance, a percentile).
struct RefLine {
  RefLineKind kind = RefLineKind::kHorizontal;
  double value = 0.0;
  std::string name;  ///< Drawn next to the line.
  cv::Scalar color = cv::Scalar(80, 80, 80);
};

struct XyChart {
  std::string title;
  Axis x, y;
  std::vector<Series> series;
  std::vector<RefLine> lines;
  int width_px = 900, height_px = 500;
};

/// Renders the chart into a new width_px x height_px 8UC3 image.
cv::Mat render(const XyChart& chart);
/// Draws the chart into `area` of `img` (8UC3); the chart's own size is ignored.
void draw(const XyChart& chart, cv::Mat& img, const cv::Rect& area);

}  // namespace twinsight::plot
