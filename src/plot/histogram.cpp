#include "twinsight/plot/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "twinsight/plot/chart_area.hpp"

namespace twinsight::plot {
namespace {
bool valid(const Bin& b) {
  return std::isfinite(b.lo) && std::isfinite(b.hi) && std::isfinite(b.count) && b.hi > b.lo;
}
}  // namespace

std::vector<Bin> bin_values(const std::vector<double>& values, double bin_width, double origin) {
  std::map<long long, double> counts;
  if (!(bin_width > 0.0)) return {};
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    ++counts[static_cast<long long>(std::floor((v - origin) / bin_width))];
  }
  std::vector<Bin> out;
  for (const auto& [k, c] : counts) {
    out.push_back({origin + static_cast<double>(k) * bin_width,
                   origin + static_cast<double>(k + 1) * bin_width, c});
  }
  return out;
}

double bin_quantile(const std::vector<Bin>& bins, double q) {
  std::vector<Bin> b;
  double total = 0.0;
  for (const auto& x : bins) {
    if (valid(x) && x.count > 0.0) {
      b.push_back(x);
      total += x.count;
    }
  }
  if (total <= 0.0) return std::nan("");
  std::sort(b.begin(), b.end(), [](const Bin& l, const Bin& r) { return l.lo < r.lo; });
  const double target = std::clamp(q, 0.0, 1.0) * total;
  double cum = 0.0;
  for (const auto& x : b) {
    if (cum + x.count >= target) return x.lo + (target - cum) / x.count * (x.hi - x.lo);
    cum += x.count;
  }
  return b.back().hi;
}

namespace {
void draw_whole(const HistogramChart& chart, cv::Mat& img) {
  const cv::Rect area(0, 0, img.cols, img.rows);
  std::vector<double> xs, ys{0.0};
  for (const auto& b : chart.bins) {
    if (!valid(b)) continue;
    xs.push_back(b.lo);
    xs.push_back(b.hi);
    ys.push_back(b.count);
  }
  const bool empty = xs.empty();
  for (const auto& m : chart.markers) {
    (m.kind == RefLineKind::kVertical ? xs : ys).push_back(m.value);
  }
  Axis yaxis = chart.y;
  yaxis.include_zero = true;
  const Range xr = axis_range(chart.x, xs);
  const Range yr = axis_range(yaxis, ys);
  const Frame f = draw_frame(img, area, chart.title, chart.x, xr, yaxis, yr, {});
  const cv::Rect& p = f.plot_px;
  for (const auto& b : chart.bins) {
    if (!valid(b) || b.count <= 0.0) continue;
    const double x0 = std::clamp(f.px_x(b.lo), double(p.x), double(p.x + p.width));
    const double x1 = std::clamp(f.px_x(b.hi), double(p.x), double(p.x + p.width));
    const double y1 = std::clamp(f.px_y(b.count), double(p.y), double(p.y + p.height));
    const cv::Rect bar(
        cv::Point(static_cast<int>(std::lround(x0)), static_cast<int>(std::lround(y1))),
        cv::Point(
            std::max(static_cast<int>(std::lround(x1)), static_cast<int>(std::lround(x0)) + 1),
            p.y + p.height));
    cv::rectangle(img, bar, chart.color, cv::FILLED);
    if (bar.width >= 6) cv::rectangle(img, bar, kBackground, 1);
  }
  // Markers: dashed vertical lines (labels staggered) or solid horizontal ones.
  for (const auto& m : chart.markers) {
    if (!std::isfinite(m.value)) continue;
    if (m.kind == RefLineKind::kVertical) {
      if (m.value < xr.lo || m.value > xr.hi) continue;
      const int px = static_cast<int>(std::lround(f.px_x(m.value)));
      for (int y = p.y; y < p.y + p.height; y += 10) {
        cv::line(img, {px, y}, {px, std::min(y + 5, p.y + p.height)}, m.color, 2, cv::LINE_AA);
      }
      const int w = text_width(m.name, 0.5);
      const int tx = px + 5 + w < p.x + p.width ? px + 5 : px - 5 - w;
      // Stagger labels of close markers by their order.
      const auto idx = static_cast<int>(&m - chart.markers.data());
      put_text(img, m.name, {tx, p.y + 18 + 18 * idx}, 0.5, m.color);
    } else {
      if (m.value < yr.lo || m.value > yr.hi) continue;
      const int py = static_cast<int>(std::lround(f.px_y(m.value)));
      cv::line(img, {p.x, py}, {p.x + p.width, py}, m.color, 1, cv::LINE_AA);
      put_text(img, m.name, {p.x + p.width - 6 - text_width(m.name, 0.5), py - 5}, 0.5, m.color);
    }
  }
  if (empty) {
    put_no_data(img, p);
  }
  cv::rectangle(img, p, kInk, 1);
}

}  // namespace

// Drawing into a view of the area clips everything to it.
void draw(const HistogramChart& chart, cv::Mat& img, const cv::Rect& area) {
  draw_clipped(chart, img, area,
               [](const HistogramChart& c, cv::Mat& view) { draw_whole(c, view); });
}

cv::Mat render(const HistogramChart& chart) {
  return render_chart(chart, [](const HistogramChart& c, cv::Mat& img, const cv::Rect& area) {
    draw(c, img, area);
  });
}

}  // namespace twinsight::plot
