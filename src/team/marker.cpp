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

const config::Section<TeamConfig>& team_config_schema() {
  using T = TeamConfig;
  static const auto s =
      config::Section<T>()
          .flag("enabled", &T::enabled,
                "false: no marker reading; every tracklet may carry a teammate's label")
          .number("band_top_fraction", &T::band_top_fraction, 0.0, 1.0, "of box height",
                  "shoulder band starts this far down the box")
          .number("band_bottom_fraction", &T::band_bottom_fraction, 0.0, 1.0, "of box height",
                  "... and ends here, > band_top_fraction")
          .number("band_side_fraction", &T::band_side_fraction, 0.0, 0.45, "of box width",
                  "box width left out each side")
          .number("min_saturation", &T::min_saturation, 0.0, 1.0, "",
                  "HSV saturation of a marker pixel")
          .number("min_value", &T::min_value, 0.0, 1.0, "", "HSV value of a marker pixel")
          .number("field_hue_halfwidth_deg", &T::field_hue_halfwidth_deg, 0.0, 180.0, "deg",
                  "hues this near the estimated field green are grass")
          .number("own_marker_hue_deg", &T::own_marker_hue_deg, -1.0, 360.0, "deg",
                  "our own marker's hue (-1: we wear none)")
          .number("own_hue_halfwidth_deg", &T::own_hue_halfwidth_deg, 0.0, 180.0, "deg",
                  "hues this near our own marker are ours")
          .number("min_marker_fraction", &T::min_marker_fraction, 0.0, 1.0, "",
                  "band share of marker pixels that makes a view \"marked\"")
          .number("min_band_px", &T::min_band_px, 1, 1000000, "px", "smaller bands are not judged")
          .number("min_views", &T::min_views, 1, 100000, "views",
                  "judged views before a tracklet's verdict")
          .number("window_views", &T::window_views, 1, 100000, "views",
                  "the evidence's memory (running mean, then exponential)")
          .number("opponent_share", &T::opponent_share, 0.0, 1.0, "",
                  "marked share that makes the tracklet an opponent (never a teammate's label)")
          .number("own_share", &T::own_share, 0.0, 1.0, "",
                  "marked share at most for \"own\", < opponent_share")
          .check([](const config::Map& m, T& c) {
            if (c.band_top_fraction >= c.band_bottom_fraction) {
              m.fail("band_top_fraction", "less than band_bottom_fraction");
            }
            if (c.own_share >= c.opponent_share) m.fail("own_share", "less than opponent_share");
          });
  return s;
}

TeamConfig parse_team_config(const config::Map& m) { return team_config_schema().parse(m); }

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
