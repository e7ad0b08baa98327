// Timeline charts: one row per entity (e.g. a robot), x = step (frame or
// time), coloured segments = the category of each step (e.g. the label a
// robot's tracklet carried was right / wrong / none / robot unseen), with an
// optional number written on segments wide enough (e.g. the wrong label).
// Plain data + pure render functions; OpenCV drawing only; thread-compatible.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "twinsight/plot/axes.hpp"

namespace twinsight::plot {

struct TimelineCategory {
  std::string name;
  cv::Scalar color;
};

struct TimelineRow {
  std::string name;           ///< Row label (left of the row).
  std::vector<int> category;  ///< Per step: index into categories, -1 = nothing drawn.
  std::vector<int> value;     ///< Optional, per step: written on segments; < 0 = none.
};

struct TimelineChart {
  std::string title;
  Axis x;           ///< Label; min/max default to the steps' extent.
  double x0 = 0.0;  ///< x of step 0.
  double dx = 1.0;  ///< x per step (> 0).
  std::vector<TimelineCategory> categories;
  std::vector<TimelineRow> rows;  ///< Top to bottom.
  int width_px = 900, height_px = 500;
};

/// A run of equal category and value: steps [begin, end).
struct Segment {
  int begin = 0, end = 0;
  int category = -1;
  int value = -1;
};
/// The runs of one row (category -1 runs included).
std::vector<Segment> segments_of(const TimelineRow& row);

cv::Mat render(const TimelineChart& chart);
void draw(const TimelineChart& chart, cv::Mat& img, const cv::Rect& area);

}  // namespace twinsight::plot
