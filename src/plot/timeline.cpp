#include "twinsight/plot/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "twinsight/plot/chart_area.hpp"

namespace twinsight::plot {

std::vector<Segment> segments_of(const TimelineRow& row) {
  std::vector<Segment> out;
  const int n = static_cast<int>(row.category.size());
  auto value_at = [&](int i) {
    return i < static_cast<int>(row.value.size()) && row.value[static_cast<std::size_t>(i)] >= 0
               ? row.value[static_cast<std::size_t>(i)]
               : -1;
  };
  for (int i = 0; i < n; ++i) {
    const int c = row.category[static_cast<std::size_t>(i)];
    const int v = value_at(i);
    if (!out.empty() && out.back().category == c && out.back().value == v && out.back().end == i) {
      out.back().end = i + 1;
    } else {
      out.push_back({i, i + 1, c, v});
    }
  }
  return out;
}

namespace {
void draw_whole(const TimelineChart& chart, cv::Mat& img) {
  const cv::Rect area(0, 0, img.cols, img.rows);
  std::size_t steps = 0;
  for (const auto& r : chart.rows) steps = std::max(steps, r.category.size());
  const double dx = chart.dx > 0.0 && std::isfinite(chart.dx) ? chart.dx : 1.0;
  const std::vector<double> xs = {
      chart.x0, chart.x0 + dx * static_cast<double>(std::max<std::size_t>(steps, 1))};
  const Range xr = axis_range(chart.x, xs);
  // Rows at y = n-1 .. 0 from top to bottom, each one unit high.
  const auto n = static_cast<double>(std::max<std::size_t>(chart.rows.size(), 1));
  Axis y;
  for (std::size_t i = 0; i < chart.rows.size(); ++i) {
    y.ticks.emplace_back(n - 0.5 - static_cast<double>(i), chart.rows[i].name);
  }
  if (y.ticks.empty()) y.ticks.emplace_back(-1.0, "");  // no numeric ticks on an empty chart
  const Range yr{0.0, n};
  std::vector<LegendEntry> legend;
  for (const auto& c : chart.categories) legend.push_back({c.name, c.color, LegendMark::kBox});
  const Frame f = draw_frame(img, area, chart.title, chart.x, xr, y, yr, legend);
  const cv::Rect& p = f.plot_px;
  const int ncat = static_cast<int>(chart.categories.size());
  for (std::size_t r = 0; r < chart.rows.size(); ++r) {
    const double top_v = n - static_cast<double>(r);
    const int y0 = static_cast<int>(std::lround(f.px_y(top_v))) + 3;
    const int y1 = static_cast<int>(std::lround(f.px_y(top_v - 1.0))) - 3;
    if (y1 <= y0) continue;
    for (const Segment& s : segments_of(chart.rows[r])) {
      if (s.category < 0 || s.category >= ncat) continue;
      const double a = chart.x0 + dx * s.begin, b = chart.x0 + dx * s.end;
      if (b < xr.lo || a > xr.hi) continue;
      const int x0 = static_cast<int>(std::lround(std::max(f.px_x(a), double(p.x))));
      const int x1 = std::max(
          x0 + 1, static_cast<int>(std::lround(std::min(f.px_x(b), double(p.x + p.width)))));
      const cv::Rect box(x0, y0, x1 - x0, y1 - y0);
      cv::rectangle(img, box, chart.categories[static_cast<std::size_t>(s.category)].color,
                    cv::FILLED);
      if (s.value >= 0) {
        const std::string t = std::to_string(s.value);
        const int w = text_width(t, 0.45);
        if (box.width >= w + 6 && box.height >= 14) {
          put_text(img, t, {box.x + box.width / 2 - w / 2, box.y + box.height / 2 + 5}, 0.45, kInk);
        }
      }
    }
    if (r + 1 < chart.rows.size()) {
      const int py = static_cast<int>(std::lround(f.px_y(top_v - 1.0)));
      cv::line(img, {p.x, py}, {p.x + p.width, py}, kGrid, 1);
    }
  }
  if (chart.rows.empty() || steps == 0) {
    put_no_data(img, p);
  }
  cv::rectangle(img, p, kInk, 1);
}

}  // namespace

// Drawing into a view of the area clips everything to it.
void draw(const TimelineChart& chart, cv::Mat& img, const cv::Rect& area) {
  draw_clipped(chart, img, area,
               [](const TimelineChart& c, cv::Mat& view) { draw_whole(c, view); });
}

cv::Mat render(const TimelineChart& chart) {
  return render_chart(chart, [](const TimelineChart& c, cv::Mat& img, const cv::Rect& area) {
    draw(c, img, area);
  });
}

}  // namespace twinsight::plot
