// Histogram (bar) charts of pre-binned counts, with labelled markers (e.g.
// p50 and p99). Plain data + pure render functions; OpenCV drawing only;
// thread-compatible. Bins with a NaN edge or count are skipped.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "twinsight/plot/axes.hpp"
#include "twinsight/plot/xy_chart.hpp"

namespace twinsight::plot {

struct Bin {
  double lo = 0.0, hi = 0.0;  ///< Edges, x units, lo < hi.
  double count = 0.0;
};

struct HistogramChart {
  std::string title;
  Axis x, y;  ///< y auto range always includes 0.
  std::vector<Bin> bins;
  cv::Scalar color = cv::Scalar(178, 114, 0);
  std::vector<RefLine> markers;  ///< Usually vertical lines.
  int width_px = 900, height_px = 500;
};

/// Counts `values` (NaN skipped) into bins of `bin_width` starting at `origin`.
std::vector<Bin> bin_values(const std::vector<double>& values, double bin_width, double origin = 0);
/// The q-quantile (q in [0, 1]) of binned data, linear within the bin; NaN when empty.
double bin_quantile(const std::vector<Bin>& bins, double q);

cv::Mat render(const HistogramChart& chart);
void draw(const HistogramChart& chart, cv::Mat& img, const cv::Rect& area);

}  // namespace twinsight::plot
