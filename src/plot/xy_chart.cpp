#include "twinsight/plot/xy_chart.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "twinsight/plot/chart_area.hpp"

namespace twinsight::plot {
namespace {

bool finite_pair(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

// A reference line's label on a white box, readable over the data.
void put_label(cv::Mat& img, const std::string& text, cv::Point origin, const cv::Scalar& color) {
  const int w = text_width(text, 0.45);
  cv::rectangle(img, cv::Rect(origin.x - 3, origin.y - 13, w + 6, 17), kBackground, cv::FILLED);
  put_text(img, text, origin, 0.45, color);
}

void draw_ref_line(cv::Mat& img, const Frame& f, const RefLine& l) {
  const cv::Rect& p = f.plot_px;
  if (!std::isfinite(l.value)) return;
  if (l.kind == RefLineKind::kVertical) {
    if (l.value < f.x.lo || l.value > f.x.hi) return;
    const int px = static_cast<int>(std::lround(f.px_x(l.value)));
    for (int y = p.y; y < p.y + p.height; y += 10) {  // dashed
      cv::line(img, {px, y}, {px, std::min(y + 5, p.y + p.height)}, l.color, 2, cv::LINE_AA);
    }
    if (!l.name.empty()) {
      const int w = text_width(l.name, 0.45);
      const int tx = px + 5 + w < p.x + p.width ? px + 5 : px - 5 - w;
      put_label(img, l.name, {tx, p.y + 16}, l.color);
    }
  } else {
    if (l.value < f.y.lo || l.value > f.y.hi) return;
    const int py = static_cast<int>(std::lround(f.px_y(l.value)));
    for (int x = p.x; x < p.x + p.width; x += 10) {
      cv::line(img, {x, py}, {std::min(x + 5, p.x + p.width), py}, l.color, 2, cv::LINE_AA);
    }
    if (!l.name.empty()) {
      const int ty = py - 6 > p.y + 14 ? py - 6 : py + 17;
      put_label(img, l.name, {p.x + p.width - 8 - text_width(l.name, 0.45), ty}, l.color);
    }
  }
}

void draw_series(cv::Mat& img, const Frame& f, const Series& s) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const cv::Rect& p = f.plot_px;
  const cv::Rect clip(p.x, p.y, p.width + 1, p.height + 1);
  if (s.kind != SeriesKind::kScatter) {
    bool have_prev = false;
    cv::Point2d prev;
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite_pair(s.x[i], s.y[i])) {
        have_prev = false;
        continue;
      }
      const cv::Point2d cur(f.px_x(s.x[i]), f.px_y(s.y[i]));
      if (have_prev) {
        // Clip in pixel space (large values stay finite in double first).
        cv::Point a(static_cast<int>(std::lround(std::clamp(prev.x, -1e6, 1e6))),
                    static_cast<int>(std::lround(std::clamp(prev.y, -1e6, 1e6))));
        cv::Point b(static_cast<int>(std::lround(std::clamp(cur.x, -1e6, 1e6))),
                    static_cast<int>(std::lround(std::clamp(cur.y, -1e6, 1e6))));
        if (cv::clipLine(clip, a, b)) cv::line(img, a, b, s.color, s.thickness_px, cv::LINE_AA);
      }
      prev = cur;
      have_prev = true;
    }
  }
  if (s.kind != SeriesKind::kLine) {
    const int r = std::max(1, s.dot_radius_px);
    for (std::size_t i = 0; i < n; ++i) {
      if (!f.inside(s.x[i], s.y[i])) continue;
      cv::circle(img, f.to_px(s.x[i], s.y[i]), r, s.color, cv::FILLED, cv::LINE_AA);
    }
  }
}

}  // namespace

namespace {
void draw_whole(const XyChart& chart, cv::Mat& img) {
  const cv::Rect area(0, 0, img.cols, img.rows);
  std::vector<double> xs, ys;
  for (const auto& s : chart.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite_pair(s.x[i], s.y[i])) continue;  // a NaN partner does not widen the range
      xs.push_back(s.x[i]);
      ys.push_back(s.y[i]);
    }
  }
  for (const auto& l : chart.lines) {
    (l.kind == RefLineKind::kVertical ? xs : ys).push_back(l.value);
  }
  const Range xr = axis_range(chart.x, xs);
  const Range yr = axis_range(chart.y, ys);
  std::vector<LegendEntry> legend;
  for (const auto& s : chart.series) {
    if (s.name.empty()) continue;
    legend.push_back(
        {s.name, s.color, s.kind == SeriesKind::kScatter ? LegendMark::kDot : LegendMark::kLine});
  }
  const Frame f = draw_frame(img, area, chart.title, chart.x, xr, chart.y, yr, legend);
  for (const auto& s : chart.series) draw_series(img, f, s);
  for (const auto& l : chart.lines) draw_ref_line(img, f, l);
  if (xs.empty()) {
    put_no_data(img, f.plot_px);
  }
  cv::rectangle(img, f.plot_px, kInk, 1);
}

}  // namespace

// Drawing into a view of the area clips everything to it.
void draw(const XyChart& chart, cv::Mat& img, const cv::Rect& area) {
  draw_clipped(chart, img, area, [](const XyChart& c, cv::Mat& view) { draw_whole(c, view); });
}

cv::Mat render(const XyChart& chart) {
  return render_chart(
      chart, [](const XyChart& c, cv::Mat& img, const cv::Rect& area) { draw(c, img, area); });
}

}  // namespace twinsight::plot
