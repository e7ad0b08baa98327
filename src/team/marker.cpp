#include "twinsight/team/marker.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "twinsight/core/angle.hpp"

namespace twinsight::team {
namespace {

/// Circular distance of two hues, degrees in [0, 180].
double hue_distance_deg(double a, double b) {
  return rad_to_deg(angle_distance(deg_to_rad(a), deg_to_rad(b)));
}

}  // namespace

TeamConfig parse_team_config(const config::Map& m) {
  TeamConfig c;
  m.read("enabled", c.enabled);
  m.read("band_top_fraction", c.band_top_fraction, 0.0, 1.0);
  m.read("band_bottom_fraction", c.band_bottom_fraction, 0.0, 1.0);
  m.read("band_side_fraction", c.band_side_fraction, 0.0, 0.45);
  m.read("min_saturation", c.min_saturation, 0.0, 1.0);
  m.read("min_value", c.min_value, 0.0, 1.0);
  m.read("field_hue_halfwidth_deg", c.field_hue_halfwidth_deg, 0.0, 180.0);
  m.read("own_marker_hue_deg", c.own_marker_hue_deg, -1.0, 360.0);
  m.read("own_hue_halfwidth_deg", c.own_hue_halfwidth_deg, 0.0, 180.0);
  m.read("min_marker_fraction", c.min_marker_fraction, 0.0, 1.0);
  m.read("min_band_px", c.min_band_px, 1, 1000000);
  m.read("min_views", c.min_views, 1, 100000);
  m.read("window_views", c.window_views, 1, 100000);
  m.read("opponent_share", c.opponent_share, 0.0, 1.0);
  m.read("own_share", c.own_share, 0.0, 1.0);
  if (c.band_top_fraction >= c.band_bottom_fraction) {
    m.fail("band_top_fraction", "less than band_bottom_fraction");
  }
  if (c.own_share >= c.opponent_share) m.fail("own_share", "less than opponent_share");
  m.finish();
  return c;
}

bool is_marker_hue(double hue_deg, double field_hue_deg, const TeamConfig& cfg) {
  if (hue_distance_deg(hue_deg, field_hue_deg) <= cfg.field_hue_halfwidth_deg) return false;
  return cfg.own_marker_hue_deg < 0.0 ||
         hue_distance_deg(hue_deg, cfg.own_marker_hue_deg) > cfg.own_hue_halfwidth_deg;
}

MarkerReading read_marker(const cv::Mat& bgr, const cv::Rect2f& box, double field_hue_deg,
                          const TeamConfig& cfg) {
  MarkerReading r;
  const double side = cfg.band_side_fraction * box.width;
  const cv::Rect band(cvRound(box.x + side), cvRound(box.y + cfg.band_top_fraction * box.height),
                      cvRound(box.width - 2.0 * side),
                      cvRound((cfg.band_bottom_fraction - cfg.band_top_fraction) * box.height));
  const cv::Rect inside = band & cv::Rect(0, 0, bgr.cols, bgr.rows);
  r.band_px = band.area();
  if (band.area() < cfg.min_band_px || inside != band) {
    r.status = MarkerStatus::kUnjudged;
    return r;
  }
  cv::Mat hsv;
  cv::cvtColor(bgr(band), hsv, cv::COLOR_BGR2HSV);  // H in [0, 180), S and V in [0, 255]
  const int s_min = cvCeil(cfg.min_saturation * 255.0);
  const int v_min = cvCeil(cfg.min_value * 255.0);
  int marked = 0;
  for (int y = 0; y < hsv.rows; ++y) {
    const auto* p = hsv.ptr<cv::Vec3b>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      if (p[x][1] < s_min || p[x][2] < v_min) continue;
      if (is_marker_hue(2.0 * p[x][0], field_hue_deg, cfg)) ++marked;
    }
  }
  r.marker_fraction = static_cast<double>(marked) / band.area();
  r.status = r.marker_fraction >= cfg.min_marker_fraction ? MarkerStatus::kMarked
                                                          : MarkerStatus::kPlain;
  return r;
}

void add_view(TeamEvidence& e, MarkerStatus s, const TeamConfig& cfg) {
  if (s != MarkerStatus::kMarked && s != MarkerStatus::kPlain) return;
  e.judged_views = std::min(e.judged_views + 1, cfg.window_views);
  const double x = s == MarkerStatus::kMarked ? 1.0 : 0.0;
  e.marked_share += (x - e.marked_share) / e.judged_views;
}

TeamVerdict judge_team(const TeamEvidence& e, const TeamConfig& cfg) {
  if (!cfg.enabled || e.judged_views < std::min(cfg.min_views, cfg.window_views)) {
    return TeamVerdict::kUnknown;
  }
  if (e.marked_share >= cfg.opponent_share) return TeamVerdict::kOpponent;
  if (e.marked_share <= cfg.own_share) return TeamVerdict::kOwn;
  return TeamVerdict::kUnknown;
}

const char* to_string(MarkerStatus s) {
  switch (s) {
    case MarkerStatus::kNotMeasured:
      return "not_measured";
    case MarkerStatus::kMarked:
      return "marked";
    case MarkerStatus::kPlain:
      return "plain";
    case MarkerStatus::kUnjudged:
      return "unjudged";
  }
  return "unknown";
}

const char* to_string(TeamVerdict v) {
  switch (v) {
    case TeamVerdict::kUnknown:
      return "unknown";
    case TeamVerdict::kOwn:
      return "own";
    case TeamVerdict::kOpponent:
      return "opponent";
  }
  return "unknown";
}

}  // namespace twinsight::team
