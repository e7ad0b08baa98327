#include "twinsight/plot/axes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace twinsight::plot {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTitleScale = 0.65;
constexpr double kLabelScale = 0.5;
constexpr double kTickScale = 0.45;
constexpr int kTitleRowPx = 30;
constexpr int kLegendRowPx = 22;

bool finite(double v) { return std::isfinite(v); }

// Axis label drawn vertically, reading bottom to top, centred on `centre`.
void put_vertical_text(cv::Mat& img, const std::string& text, cv::Point centre, double scale,
                       const cv::Scalar& color) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, kFont, scale, 1, &base);
  cv::Mat tile(sz.height + base + 4, sz.width + 4, CV_8UC3, kBackground);
  cv::putText(tile, text, {2, sz.height + 2}, kFont, scale, color, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(tile, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols,
               rotated.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.area() <= 0) return;
  rotated(cv::Rect(clipped.x - dst.x, clipped.y - dst.y, clipped.width, clipped.height))
      .copyTo(img(clipped));
}

void draw_legend(cv::Mat& img, const cv::Rect& area, int y_mid,
                 const std::vector<LegendEntry>& legend) {
  constexpr int kMarkPx = 22, kGapPx = 16;
  int total = 0;
  for (const auto& e : legend) total += kMarkPx + 6 + text_width(e.name, kLabelScale) + kGapPx;
  int x = std::max(area.x + 8, area.x + area.width - total - 8);
  for (const auto& e : legend) {
    switch (e.mark) {
      case LegendMark::kLine:
        cv::line(img, {x, y_mid}, {x + kMarkPx, y_mid}, e.color, 2, cv::LINE_AA);
        break;
      case LegendMark::kDot:
        cv::circle(img, {x + kMarkPx / 2, y_mid}, 4, e.color, cv::FILLED, cv::LINE_AA);
        break;
      case LegendMark::kBox:
        cv::rectangle(img, cv::Rect(x + 3, y_mid - 6, kMarkPx - 6, 12), e.color, cv::FILLED);
        cv::rectangle(img, cv::Rect(x + 3, y_mid - 6, kMarkPx - 6, 12), kInk, 1);
        break;
    }
    x += kMarkPx + 6;
    put_text(img, e.name, {x, y_mid + 5}, kLabelScale, kInk);
    x += text_width(e.name, kLabelScale) + kGapPx;
  }
}

}  // namespace

double nice_step(double span, int target_ticks) {
  if (!(span > 0.0) || !finite(span)) return 1.0;
  const double raw = span / std::max(1, target_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw * 0.999) return m * mag;
  }
  return 10.0 * mag;
}

Range axis_range(const Axis& axis, const std::vector<double>& values, int target_ticks) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const double v : values) {
    if (!finite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!finite(lo)) lo = hi = 0.0;
  const bool empty = values.empty() || lo > hi;
  if (axis.include_zero) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  if (finite(axis.min)) lo = axis.min;
  if (finite(axis.max)) hi = axis.max;
  if (empty && !finite(axis.min) && !finite(axis.max)) return {0.0, 1.0};
  if (!(hi > lo)) {
    const double pad = lo == 0.0 ? 0.5 : std::abs(lo) * 0.5;
    if (!finite(axis.min)) lo -= pad;
    if (!finite(axis.max)) hi += pad;
    if (!(hi > lo)) hi = lo + 1.0;
  }
  const double step = nice_step(hi - lo, target_ticks);
  if (!finite(axis.min)) lo = std::floor(lo / step + 1e-9) * step;
  if (!finite(axis.max)) hi = std::ceil(hi / step - 1e-9) * step;
  return {lo, hi};
}

std::vector<double> ticks_of(const Range& r, int target_ticks) {
  const double step = nice_step(r.hi - r.lo, target_ticks);
  std::vector<double> out;
  const double first = std::ceil(r.lo / step - 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {
    const double v = first + i * step;
    if (v > r.hi + step * 1e-9) break;
    out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return out;
}

std::string format_tick(double v, double step) {
  int decimals = 0;
  if (step > 0.0 && finite(step)) {
    decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
    // Steps like 0.25 need one more digit than their magnitude.
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) > 1e-6) ++decimals;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

double Frame::px_x(double v) const {
  return plot_px.x + (v - x.lo) / (x.hi - x.lo) * plot_px.width;
}

double Frame::px_y(double v) const {
  return plot_px.y + plot_px.height - (v - y.lo) / (y.hi - y.lo) * plot_px.height;
}

cv::Point Frame::to_px(double vx, double vy) const {
  return {static_cast<int>(std::lround(px_x(vx))), static_cast<int>(std::lround(px_y(vy)))};
}

bool Frame::inside(double vx, double vy) const {
  return finite(vx) && finite(vy) && vx >= x.lo && vx <= x.hi && vy >= y.lo && vy <= y.hi;
}

void put_text(cv::Mat& img, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& color, int thickness) {
  cv::putText(img, text, origin, kFont, scale, color, thickness, cv::LINE_AA);
}

int text_width(const std::string& text, double scale, int thickness) {
  int base = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &base).width;
}

cv::Scalar palette(std::size_t i) {
  // Okabe-Ito: blue, orange, bluish green, vermillion, reddish purple, sky blue, yellow.
  static const std::array<cv::Scalar, 7> kColors = {
      cv::Scalar(178, 114, 0), cv::Scalar(0, 159, 230),   cv::Scalar(115, 158, 0),
      cv::Scalar(0, 94, 213),  cv::Scalar(167, 121, 204), cv::Scalar(233, 180, 86),
      cv::Scalar(66, 228, 240)};
  return kColors[i % kColors.size()];
}

Frame draw_frame(cv::Mat& img, const cv::Rect& area, const std::string& title, const Axis& x,
                 const Range& xr, const Axis& y, const Range& yr,
                 const std::vector<LegendEntry>& legend) {
  img(area & cv::Rect(0, 0, img.cols, img.rows)).setTo(kBackground);
  // Left margin fits the widest y tick text.
  const std::vector<double> yt = ticks_of(yr);
  const double ystep = nice_step(yr.hi - yr.lo, 6);
  int ytick_w = 0;
  if (y.ticks.empty()) {
    for (const double v : yt)
      ytick_w = std::max(ytick_w, text_width(format_tick(v, ystep), kTickScale));
  } else {
    for (const auto& [v, s] : y.ticks) ytick_w = std::max(ytick_w, text_width(s, kLabelScale));
  }
  const int left = 12 + (y.label.empty() ? 0 : 22) + ytick_w + 8;
  const int top = kTitleRowPx + (legend.empty() ? 6 : kLegendRowPx + 4);
  const int bottom = 30 + (x.label.empty() ? 0 : 24);
  const int right = 20;
  Frame f;
  f.plot_px = cv::Rect(area.x + left, area.y + top, std::max(10, area.width - left - right),
                       std::max(10, area.height - top - bottom));
  f.x = xr;
  f.y = yr;
  const cv::Rect& p = f.plot_px;

  // Title (left-aligned over the plot area) and legend strip.
  put_text(img, title, {p.x, area.y + 21}, kTitleScale, kInk, 1);
  if (!legend.empty()) draw_legend(img, area, area.y + kTitleRowPx + 8, legend);

  // Grid and ticks.
  const std::vector<double> xt = ticks_of(xr);
  const double xstep = nice_step(xr.hi - xr.lo, 6);
  std::vector<std::pair<double, std::string>> xticks, yticks;
  if (x.ticks.empty()) {
    for (const double v : xt) xticks.emplace_back(v, format_tick(v, xstep));
  } else {
    xticks = x.ticks;
  }
  if (y.ticks.empty()) {
    for (const double v : yt) yticks.emplace_back(v, format_tick(v, ystep));
  } else {
    yticks = y.ticks;
  }
  for (const auto& [v, s] : xticks) {
    if (v < xr.lo || v > xr.hi) continue;
    const int px = static_cast<int>(std::lround(f.px_x(v)));
    if (x.ticks.empty()) cv::line(img, {px, p.y}, {px, p.y + p.height}, kGrid, 1);
    cv::line(img, {px, p.y + p.height}, {px, p.y + p.height + 5}, kInk, 1);
    put_text(img, s, {px - text_width(s, kTickScale) / 2, p.y + p.height + 20}, kTickScale, kInk);
  }
  for (const auto& [v, s] : yticks) {
    if (v < yr.lo || v > yr.hi) continue;
    const int py = static_cast<int>(std::lround(f.px_y(v)));
    if (y.ticks.empty()) cv::line(img, {p.x, py}, {p.x + p.width, py}, kGrid, 1);
    cv::line(img, {p.x - 5, py}, {p.x, py}, kInk, 1);
    const double scale = y.ticks.empty() ? kTickScale : kLabelScale;
    put_text(img, s, {p.x - 8 - text_width(s, scale), py + 5}, scale, kInk);
  }
  cv::rectangle(img, p, kInk, 1);

  if (!x.label.empty()) {
    put_text(img, x.label,
             {p.x + p.width / 2 - text_width(x.label, kLabelScale) / 2, p.y + p.height + 44},
             kLabelScale, kInk);
  }
  if (!y.label.empty()) {
    put_vertical_text(img, y.label, {area.x + 20, p.y + p.height / 2}, kLabelScale, kInk);
  }
  return f;
}

}  // namespace twinsight::plot
