// What every chart kind does the same around its own drawing: the clipped view
// it draws into, the image render() makes, the "no data" note. Pure.
#pragma once
#include <algorithm>
#include <opencv2/core.hpp>

#include "twinsight/plot/axes.hpp"

namespace twinsight::plot {

/// Calls draw_whole(chart, view) with `view` the part of `img` that `area` covers
/// (clipped to the image, so drawing clips to it); nothing when under 2 x 2 px.
template <typename Chart, typename DrawWhole>
void draw_clipped(const Chart& chart, cv::Mat& img, const cv::Rect& area, DrawWhole draw_whole) {
  const cv::Rect r = area & cv::Rect(0, 0, img.cols, img.rows);
  if (r.width < 2 || r.height < 2) return;
  cv::Mat view = img(r);
  draw_whole(chart, view);
}

/// A chart.width_px x chart.height_px image (at least 120 x 60), 8UC3 on the background,
/// with draw(chart, img, area) over all of it.
template <typename Chart, typename Draw>
cv::Mat render_chart(const Chart& chart, Draw draw) {
  cv::Mat img(std::max(60, chart.height_px), std::max(120, chart.width_px), CV_8UC3, kBackground);
  draw(chart, img, cv::Rect(0, 0, img.cols, img.rows));
  return img;
}

/// "no data", centred in the plot area `p`.
inline void put_no_data(cv::Mat& img, const cv::Rect& p) {
  const std::string msg = "no data";
  put_text(img, msg, {p.x + p.width / 2 - text_width(msg, 0.7) / 2, p.y + p.height / 2}, 0.7, kInk);
}

}  // namespace twinsight::plot
