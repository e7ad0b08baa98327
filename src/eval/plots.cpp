#include "twinsight/eval/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "twinsight/core/angle.hpp"
#include "twinsight/plot/png.hpp"
#include "twinsight/plot/timeline.hpp"
#include "twinsight/plot/xy_chart.hpp"

namespace twinsight::eval {
namespace {

constexpr int kWidthPx = 900;
const cv::Scalar kScatter(200, 160, 120);  // light blue-grey, BGR
const cv::Scalar kMedian(0, 94, 213);      // vermillion
const cv::Scalar kTolerance(115, 158, 0);  // bluish green

std::string fmt(const char* f, double a) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a);
  return buf;
}

// One panel: y against distance, scatter + binned median; the y axis ends at
// `y_max` (points above are counted in the title, not drawn).
cv::Mat error_panel(const std::string& title, const std::string& what, const std::string& unit,
                    const std::vector<double>& dist, const std::vector<double>& err, double y_max,
                    double tolerance, const std::string& tolerance_name, double x_max) {
  int n = 0, above = 0;
  for (const double e : err) {
    if (!std::isfinite(e)) continue;
    ++n;
    if (e > y_max) ++above;
  }
  std::vector<double> centres, medians;
  binned_median(dist, err, 0.5, 3, centres, medians);
  plot::XyChart c;
  c.title = title + what + " against distance (n " + std::to_string(n);
  if (above > 0) c.title += ", " + std::to_string(above) + " above the axis not shown";
  c.title += ")";
  c.x.label = "true distance (m)";
  c.x.min = 0.0;
  c.x.max = x_max;
  c.y.label = what + " (" + unit + ")";
  c.y.min = 0.0;
  c.y.max = y_max;
  c.series.push_back({"matched robot", plot::SeriesKind::kScatter, dist, err, kScatter, 1, 2});
  c.series.push_back(
      {"median per 0.5 m", plot::SeriesKind::kLineWithDots, centres, medians, kMedian, 2, 4});
  if (std::isfinite(tolerance)) {
    c.lines.push_back({plot::RefLineKind::kHorizontal, tolerance, tolerance_name, kTolerance});
  }
  c.width_px = kWidthPx;
  c.height_px = 300;
  return plot::render(c);
}

// Axis end: the value under which 98 % of the finite values lie, at least `floor`, rounded up.
double axis_end(std::vector<double> v, double floor, double step) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  const double p = v.empty() ? floor : std::max(floor, percentile(v, 0.98) * 1.1);
  return std::ceil(p / step) * step;
}

}  // namespace

void binned_median(const std::vector<double>& x, const std::vector<double>& y, double bin_m,
                   int min_count, std::vector<double>& centres, std::vector<double>& medians) {
  centres.clear();
  medians.clear();
  if (!(bin_m > 0.0)) return;
  std::map<long long, std::vector<double>> bins;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    bins[static_cast<long long>(std::floor(x[i] / bin_m))].push_back(y[i]);
  }
  for (auto& [k, v] : bins) {
    if (static_cast<int>(v.size()) < min_count) continue;
    centres.push_back((static_cast<double>(k) + 0.5) * bin_m);
    medians.push_back(median(std::move(v)));
  }
}

cv::Mat render_error_vs_distance(const Table1& t, const std::string& title) {
  std::vector<double> dist, heading_deg, foot_px, ground_pct;
  double x_max = 1.0;
  for (const RobotFrame& r : t.robot_frames) {
    if (r.state == RobotFrameState::kNotVisible || r.state == RobotFrameState::kMissed ||
        r.state == RobotFrameState::kNotCounted) {
      continue;
    }
    dist.push_back(r.distance_m);
    x_max = std::max(x_max, r.distance_m);
    heading_deg.push_back(rad_to_deg(r.heading_error_rad));
    foot_px.push_back(r.foot_error_px);
    ground_pct.push_back(r.distance_m > 0.0 ? 100.0 * r.ground_error_m / r.distance_m : NAN);
  }
  x_max = std::ceil(x_max);
  const std::vector<cv::Mat> panels = {
      error_panel(title + ": ", "heading error", "deg", dist, heading_deg, 180.0, 18.0,
                  "18 deg (Table 1)", x_max),
      error_panel("", "foot error", "px", dist, foot_px, axis_end(foot_px, 24.0, 4.0), 8.0,
                  "8 px (Table 1)", x_max),
      error_panel("", "ground error / distance", "%", dist, ground_pct,
                  axis_end(ground_pct, 10.0, 5.0), NAN, "", x_max)};
  return plot::stack_vertically(panels);
}

cv::Mat render_identity_timeline(const Table1& t, const std::string& title) {
  std::set<int> ids;
  int frames = t.frames;
  for (const RobotFrame& r : t.robot_frames) {
    ids.insert(r.robot_id);
    frames = std::max(frames, r.frame + 1);
  }
  plot::TimelineChart c;
  c.title = title + ": label carried per frame (number = the wrong label)";
  c.x.label = "frame";
  c.categories = {{"right", cv::Scalar(115, 158, 0)},
                  {"wrong", cv::Scalar(0, 94, 213)},
                  {"no label", cv::Scalar(0, 159, 230)},
                  {"missed", cv::Scalar(160, 160, 160)},
                  {"not visible", cv::Scalar(232, 232, 232)},
                  {"not counted (< 50 % visible or out of range)", cv::Scalar(205, 205, 205)}};
  std::map<int, std::size_t> row_of;
  for (const int id : ids) {
    row_of[id] = c.rows.size();
    c.rows.push_back({"robot " + std::to_string(id),
                      std::vector<int>(static_cast<std::size_t>(frames), -1),
                      std::vector<int>(static_cast<std::size_t>(frames), -1)});
  }
  for (const RobotFrame& r : t.robot_frames) {
    if (r.frame < 0) continue;
    plot::TimelineRow& row = c.rows[row_of[r.robot_id]];
    const auto f = static_cast<std::size_t>(r.frame);
    switch (r.state) {
      case RobotFrameState::kRight:
        row.category[f] = 0;
        break;
      case RobotFrameState::kWrong:
        row.category[f] = 1;
        row.value[f] = r.label;
        break;
      case RobotFrameState::kUnlabelled:
        row.category[f] = 2;
        break;
      case RobotFrameState::kMissed:
        row.category[f] = 3;
        break;
      case RobotFrameState::kNotVisible:
        row.category[f] = 4;
        break;
      case RobotFrameState::kNotCounted:
        row.category[f] = 5;
        break;
    }
  }
  c.width_px = kWidthPx;
  c.height_px = std::max(260, 120 + 56 * static_cast<int>(c.rows.size()));
  return plot::render(c);
}

cv::Mat render_ms_per_frame(const std::vector<double>& frame_ms, const std::string& title) {
  plot::XyChart c;
  std::vector<double> x;
  for (std::size_t i = 0; i < frame_ms.size(); ++i) x.push_back(static_cast<double>(i));
  const double med = median(frame_ms), p99 = percentile(frame_ms, 0.99);
  const double y_max = frame_ms.empty() ? 1.0 : std::max({1.0, p99 * 1.5, med * 3.0});
  int above = 0;
  for (const double v : frame_ms) above += v > y_max ? 1 : 0;
  c.title = title + ": whole chain per frame (offline, excluding image loading)";
  if (above > 0) c.title += ", " + std::to_string(above) + " above axis";
  c.x.label = "frame";
  c.y.label = "ms per frame";
  c.y.min = 0.0;
  c.y.max = std::ceil(y_max);
  c.series.push_back({"", plot::SeriesKind::kLine, x, frame_ms, plot::palette(0), 1, 2});
  if (!frame_ms.empty()) {
    c.lines.push_back({plot::RefLineKind::kHorizontal, med, fmt("median %.2f ms", med), kMedian});
    c.lines.push_back({plot::RefLineKind::kHorizontal, p99, fmt("p99 %.2f ms", p99), kTolerance});
  }
  c.width_px = kWidthPx;
  c.height_px = 500;
  return plot::render(c);
}

Status write_eval_plots(const RunResult& r, const std::string& sequence_name,
                        const std::string& dir, std::vector<std::string>& written) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return Status::error(StatusCode::kIoError, dir + ": cannot create folder: " + ec.message());
  std::vector<std::pair<std::string, cv::Mat>> files = {
      {dir + "/error_vs_distance.png", render_error_vs_distance(r.table, sequence_name)},
      {dir + "/identity_timeline.png", render_identity_timeline(r.table, sequence_name)}};
  if (!r.frame_ms.empty()) {
    files.emplace_back(dir + "/ms_per_frame.png", render_ms_per_frame(r.frame_ms, sequence_name));
  }
  for (const auto& [path, img] : files) {
    const Status s = plot::save_png(img, path);
    if (!s.is_ok()) return s;
    written.push_back(path);
  }
  return Status::ok();
}

}  // namespace twinsight::eval
