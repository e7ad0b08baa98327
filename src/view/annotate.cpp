#include "twinsight/view/annotate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "twinsight/core/angle.hpp"

namespace twinsight::view {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
constexpr int kLineHeightPx = 17;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrey(160, 160, 160);
const cv::Scalar kSeen(0, 230, 255);       // yellow: seen heading
const cv::Scalar kBroadcast(255, 220, 0);  // cyan: broadcast heading
const cv::Scalar kFootSegmented(255, 0, 255);
const cv::Scalar kFootBoxBottom(0, 140, 255);

bool finite_px(double x, double y) {
  return std::isfinite(x) && std::isfinite(y) && std::abs(x) < 1e6 && std::abs(y) < 1e6;
}
cv::Point pt(double x, double y) {
  return {static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))};
}

/// 8-bit BGR copy of any input, scaled by `scale`.
cv::Mat to_canvas(const cv::Mat& in, double scale) {
  if (in.empty()) return cv::Mat(360, 640, CV_8UC3, cv::Scalar::all(0));
  cv::Mat m = in;
  if (m.depth() != CV_8U) {
    const double k = m.depth() == CV_16U                            ? 1.0 / 256.0
                     : (m.depth() == CV_32F || m.depth() == CV_64F) ? 255.0
                                                                    : 1.0;
    cv::Mat c;
    m.convertTo(c, CV_8U, k);
    m = c;
  }
  cv::Mat bgr;
  switch (m.channels()) {
    case 3:
      bgr = m;
      break;
    case 1:
      cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 4:
      cv::cvtColor(m, bgr, cv::COLOR_BGRA2BGR);
      break;
    default: {
      cv::Mat first;
      cv::extractChannel(m, first, 0);
      cv::cvtColor(first, bgr, cv::COLOR_GRAY2BGR);
    }
  }
  cv::Mat out;
  if (scale != 1.0 && scale > 0.0 && std::isfinite(scale)) {
    const cv::Size s(std::max(1, static_cast<int>(std::lround(bgr.cols * scale))),
                     std::max(1, static_cast<int>(std::lround(bgr.rows * scale))));
    cv::resize(bgr, out, s, 0, 0, scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  } else {
    out = bgr.clone();
  }
  return out;
}

void darken(cv::Mat& img, const cv::Rect& r, double keep) {
  const cv::Rect c = r & cv::Rect(0, 0, img.cols, img.rows);
  if (c.area() <= 0) return;
  cv::Mat roi = img(c);
  roi.convertTo(roi, -1, keep);
}

void text(cv::Mat& img, const std::string& s, cv::Point at, const cv::Scalar& colour,
          bool boxed = false) {
  if (boxed) {
    int base = 0;
    const cv::Size ts = cv::getTextSize(s, kFont, kFontScale, 1, &base);
    cv::rectangle(img, cv::Rect(at.x - 1, at.y - ts.height - 2, ts.width + 2, ts.height + base + 3),
                  cv::Scalar::all(0), cv::FILLED);
  }
  cv::putText(img, s, at, kFont, kFontScale, colour, 1, cv::LINE_AA);
}

/// Observer-frame heading h drawn top-down: up = forward (x), left = y.
cv::Point2d heading_dir(double h_rad) { return {-std::sin(h_rad), -std::cos(h_rad)}; }

void arrow(cv::Mat& img, cv::Point2d from, double h_rad, double len, const cv::Scalar& c, int th) {
  if (!std::isfinite(h_rad)) return;
  const cv::Point2d d = heading_dir(h_rad);
  cv::arrowedLine(img, pt(from.x, from.y), pt(from.x + d.x * len, from.y + d.y * len), c, th,
                  cv::LINE_AA, 0, 0.35);
}

/// Greedy word wrap of `s` to `width_px`.
std::vector<std::string> wrap(const std::string& s, int width_px) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t i = 0;
  while (i < s.size()) {
    std::size_t j = s.find(' ', i);
    if (j == std::string::npos) j = s.size();
    const std::string word = s.substr(i, j - i);
    const std::string cand = line.empty() ? word : line + " " + word;
    if (!line.empty() && cv::getTextSize(cand, kFont, kFontScale, 1, nullptr).width > width_px) {
      lines.push_back(line);
      line = word;
    } else {
      line = cand;
    }
    i = j + 1;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

const ident::RobotEstimate* robot_of(const Scene& s, int tracklet_id) {
  for (const ident::RobotEstimate& r : s.robots) {
    if (r.tracklet_id == tracklet_id && r.state != ident::IdState::kLost) return &r;
  }
  return nullptr;
}

bool seen_heading(const Observation& o, double& abs_rad) {
  if (!o.has_heading || o.ground_status != GroundStatus::kValid) return false;
  abs_rad = o.abs_heading_rad;
  return std::isfinite(abs_rad);
}

void draw_header(cv::Mat& img, const Scene& s, const AnnotateOptions& opt) {
  int identified = 0;
  for (const auto& r : s.robots) identified += r.state == ident::IdState::kIdentified ? 1 : 0;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "twinsight live  frame %llu  t=%.3f s  detections %zu  tracklets %zu  "
                "identified %d/%zu",
                static_cast<unsigned long long>(s.seq), to_seconds(s.stamp_ns),
                s.observations.size(), s.tracklets.size(), identified, s.robots.size());
  std::vector<std::string> lines{buf};
  for (std::string& l : wrap(opt.status_line, img.cols - 12)) lines.push_back(std::move(l));
  const int h = 6 + kLineHeightPx * static_cast<int>(lines.size());
  darken(img, cv::Rect(0, 0, img.cols, h), 0.3);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    text(img, lines[i], {6, 4 + kLineHeightPx * static_cast<int>(i + 1) - 4},
         i == 0 ? kWhite : cv::Scalar(200, 255, 200));
  }
}

void draw_detections(cv::Mat& img, const Scene& s, double k) {
  for (const Observation& o : s.observations) {
    if (finite_px(o.box.x, o.box.y) && finite_px(o.box.width, o.box.height)) {
      cv::rectangle(img,
                    cv::Rect(pt(o.box.x * k, o.box.y * k),
                             pt((o.box.x + o.box.width) * k, (o.box.y + o.box.height) * k)),
                    kWhite, 1, cv::LINE_AA);
    }
  }
}

/// After the tracklet boxes, so that a box edge does not hide its foot point.
void draw_feet(cv::Mat& img, const Scene& s, double k) {
  for (const Observation& o : s.observations) {
    if (o.foot_status != FootStatus::kNotComputed && finite_px(o.foot_px.x, o.foot_px.y)) {
      const cv::Scalar& c =
          o.foot_status == FootStatus::kSegmented ? kFootSegmented : kFootBoxBottom;
      cv::circle(img, pt(o.foot_px.x * k, o.foot_px.y * k), 4, c, cv::FILLED, cv::LINE_AA);
    }
  }
}

void draw_tracklets(cv::Mat& img, const Scene& s, const AnnotateOptions& opt) {
  const double k = opt.image_scale;
  for (const TrackletMark& t : s.tracklets) {
    if (!finite_px(t.box.x, t.box.y) || !finite_px(t.box.width, t.box.height)) continue;
    const ident::RobotEstimate* r = robot_of(s, t.id);
    const cv::Scalar c = r ? robot_colour(r->robot_id) : kGrey;
    const cv::Point tl = pt(t.box.x * k, t.box.y * k);
    const cv::Point br = pt((t.box.x + t.box.width) * k, (t.box.y + t.box.height) * k);
    const int th = t.detected ? 2 : 1;
    cv::rectangle(img, cv::Rect(tl, br), c, th, cv::LINE_AA);
    // (Appending, not "T" + to_string(): GCC 12 -O3 warns falsely on the latter.)
    std::string label = "T";
    label += std::to_string(t.id);
    if (t.state == track::TrackletState::kTentative) label += "?";
    if (r) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " R%d %.2f %s", r->robot_id, r->confidence,
                    ident::to_string(r->state));
      label += buf;
    }
    text(img, label, {tl.x, br.y + 14}, c, true);
    // Heading dial above the box.
    double seen = 0.0;
    const bool has_seen = t.detected && seen_heading(t.obs, seen);
    const bool has_bc = r && r->state == ident::IdState::kIdentified;
    if (!has_seen && !has_bc) continue;
    const double rad = std::max(4, opt.dial_radius_px);
    const cv::Point2d centre((tl.x + br.x) * 0.5, tl.y - rad - 4);
    cv::circle(img, pt(centre.x, centre.y), static_cast<int>(rad), kWhite, 1, cv::LINE_AA);
    if (has_seen) arrow(img, centre, wrap_angle(seen - opt.observer_heading_rad), rad, kSeen, 2);
    if (has_bc) {
      arrow(img, centre, wrap_angle(r->heading_rad - opt.observer_heading_rad), rad, kBroadcast, 2);
    }
  }
}

void draw_map(cv::Mat& img, const Scene& s, const AnnotateOptions& opt) {
  const cv::Rect m = map_rect(img.size(), opt);
  if (m.area() <= 0) return;
  darken(img, m, 0.25);
  cv::rectangle(img, m, kGrey, 1);
  const double range = opt.map_range_m;
  const double step_m = range > 10.0 ? 2.0 : 1.0;
  const cv::Point2d origin = map_pixel(m, range, {0.0, 0.0});
  cv::Mat roi = img(m);
  const cv::Point off(-m.x, -m.y);
  auto local = [&](cv::Point2d p) { return cv::Point2d(p.x + off.x, p.y + off.y); };
  // Grid: lines of constant x (forward) and constant y (lateral).
  const cv::Scalar grid(70, 110, 70);
  for (double x = step_m; x <= range + 1e-9; x += step_m) {
    const cv::Point2d a = local(map_pixel(m, range, {x, -range / 2}));
    const cv::Point2d b = local(map_pixel(m, range, {x, range / 2}));
    cv::line(roi, pt(a.x, a.y), pt(b.x, b.y), grid, 1);
  }
  for (double y = -std::floor(range / 2 / step_m) * step_m; y <= range / 2 + 1e-9; y += step_m) {
    const cv::Point2d a = local(map_pixel(m, range, {0.0, y}));
    const cv::Point2d b = local(map_pixel(m, range, {range, y}));
    cv::line(roi, pt(a.x, a.y), pt(b.x, b.y), grid, 1);
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "top-down, grid %.0f m", step_m);
  text(roi, buf, {4, 14}, kWhite);
  // Observer: a triangle pointing forward.
  const cv::Point2d o = local(origin);
  const std::vector<cv::Point> tri{pt(o.x, o.y - 9), pt(o.x - 6, o.y + 3), pt(o.x + 6, o.y + 3)};
  cv::fillConvexPoly(roi, tri, kWhite, cv::LINE_AA);
  // Detections' ground points.
  for (const Observation& ob : s.observations) {
    if (ob.ground_status != GroundStatus::kValid) continue;
    if (!finite_px(ob.ground_xy_m.x, ob.ground_xy_m.y)) continue;
    const cv::Point2d p = local(map_pixel(m, range, ob.ground_xy_m));
    cv::circle(roi, pt(p.x, p.y), 2, kWhite, cv::FILLED, cv::LINE_AA);
    double seen = 0.0;
    if (seen_heading(ob, seen)) {
      arrow(roi, p, wrap_angle(seen - opt.observer_heading_rad), 12, kSeen, 1);
    }
  }
  // Robots.
  for (const ident::RobotEstimate& r : s.robots) {
    if (r.state == ident::IdState::kLost) continue;
    if (!finite_px(r.ground_xy_m.x, r.ground_xy_m.y)) continue;
    const cv::Point2d p = local(map_pixel(m, range, r.ground_xy_m));
    const cv::Scalar c = robot_colour(r.robot_id);
    const bool seen_now = r.state != ident::IdState::kPredicted;
    cv::circle(roi, pt(p.x, p.y), 6, c, seen_now ? cv::FILLED : 2, cv::LINE_AA);
    arrow(roi, p, wrap_angle(r.heading_rad - opt.observer_heading_rad), 16,
          r.state == ident::IdState::kIdentified ? kBroadcast : c, 1);
    std::string name = "R";
    name += std::to_string(r.robot_id);
    text(roi, name, pt(p.x + 8, p.y - 6), c);
  }
  text(roi, "seen", {4, m.height - 6}, kSeen);
  text(roi, "broadcast", {44, m.height - 6}, kBroadcast);
}

}  // namespace

cv::Scalar robot_colour(int id) {
  static const std::array<cv::Scalar, 6> kPalette = {
      cv::Scalar(60, 60, 255),  cv::Scalar(80, 220, 80),  cv::Scalar(255, 120, 60),
      cv::Scalar(200, 80, 255), cv::Scalar(60, 200, 255), cv::Scalar(255, 200, 200)};
  if (id < 0) return kGrey;
  return kPalette[static_cast<std::size_t>(id) % kPalette.size()];
}

cv::Rect map_rect(cv::Size image_size, const AnnotateOptions& options) {
  const int side = options.map_size_px;
  if (side <= 0 || !(options.map_range_m > 0.0)) return {};
  const int s = std::min({side, image_size.width - 8, image_size.height - 8});
  if (s < 40) return {};
  return {image_size.width - s - 4, image_size.height - s - 4, s, s};
}

cv::Point2d map_pixel(const cv::Rect& map, double map_range_m, cv::Point2d xy_m) {
  const double margin = 12.0;
  const double scale = (map.width - 2.0 * margin) / map_range_m;  // px per m
  const double cx = map.x + map.width * 0.5;
  const double cy = map.y + map.height - margin;
  return {cx - xy_m.y * scale, cy - xy_m.x * scale};
}

cv::Mat annotate(const cv::Mat& bgr, const Scene& scene, const AnnotateOptions& options) {
  AnnotateOptions opt = options;
  if (!(opt.image_scale > 0.0) || !std::isfinite(opt.image_scale)) opt.image_scale = 1.0;
  if (bgr.empty()) opt.image_scale = 1.0;
  cv::Mat img = to_canvas(bgr, opt.image_scale);
  draw_detections(img, scene, opt.image_scale);
  draw_tracklets(img, scene, opt);
  draw_feet(img, scene, opt.image_scale);
  draw_map(img, scene, opt);
  draw_header(img, scene, opt);
  return img;
}

}  // namespace twinsight::view
