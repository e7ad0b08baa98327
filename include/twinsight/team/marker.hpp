// Team colour marker: RoboCup teams wear their colour on the robots' upper arms
// (the rules' "team marker"). Our robots show the configured own colour or none;
// a robot whose shoulder band shows another saturated colour is an opponent, so it
// must never carry a teammate's label, whatever its heading. The band is read in
// HSV: a pixel is marker-coloured when it is saturated and bright enough and its
// hue is far from the field green (estimated per frame by the foot stage) and from
// the own marker hue. The thresholds are about colour itself (saturation, hue
// distance), not about a venue.
// Pure; thread-compatible. Pixels, fractions of the box, hue in degrees [0, 360).
#pragma once
#include <opencv2/core.hpp>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/team.hpp"

namespace twinsight::team {

/// Config section `team:` (all keys optional).
struct TeamConfig {
  bool enabled = true;                ///< `enabled`: false: every tracklet is kUnknown.
  double band_top_fraction = 0.15;    ///< `band_top_fraction`: band starts this far down the box.
  double band_bottom_fraction = 0.45; ///< `band_bottom_fraction`: ... and ends here.
  double band_side_fraction = 0.0;    ///< `band_side_fraction`: box width left out each side.
  double min_saturation = 0.6;        ///< `min_saturation`: HSV saturation of a marker pixel, [0, 1].
  double min_value = 0.2;             ///< `min_value`: HSV value of a marker pixel, [0, 1].
  double field_hue_halfwidth_deg = 40.0;  ///< `field_hue_halfwidth_deg`: hues this near the
                                          ///< field green are grass, not a marker.
  double own_marker_hue_deg = -1.0;   ///< `own_marker_hue_deg`: our own marker's hue; < 0: none.
  double own_hue_halfwidth_deg = 25.0;///< `own_hue_halfwidth_deg`: hues this near it are ours.
  double min_marker_fraction = 0.05;  ///< `min_marker_fraction`: band share of marker pixels
                                      ///< that makes a view kMarked.
  int min_band_px = 60;               ///< `min_band_px`: smaller bands are kUnjudged.
  int min_views = 5;                  ///< `min_views`: judged views before a verdict.
  int window_views = 30;              ///< `window_views`: the evidence's memory, views.
  double opponent_share = 0.6;        ///< `opponent_share`: marked share for kOpponent.
  double own_share = 0.25;            ///< `own_share`: marked share at most for kOwn.
};

/// Reads the `team:` mapping (range-checked; band_top < band_bottom, own_share <
/// opponent_share) and calls m.finish(). Throws config::ConfigError naming key and value.
TeamConfig parse_team_config(const config::Map& m);
/// The `team:` section's keys.
const config::Section<TeamConfig>& team_config_schema();

/// One view's reading. Plain data.
struct MarkerReading {
  MarkerStatus status = MarkerStatus::kNotMeasured;
  double marker_fraction = 0.0;  ///< Of the band's pixels.
  int band_px = 0;               ///< Pixels in the band.
};

/// Is `hue_deg` a marker hue: farther than the half-widths from the field hue and
/// (when own_marker_hue_deg >= 0) from the own marker hue? Circular distances.
bool is_marker_hue(double hue_deg, double field_hue_deg, const TeamConfig& cfg);

/// Reads the shoulder band of `box` in `bgr` (8-bit BGR). `field_hue_deg`: the
/// field green's hue. A band that the image border cuts is kUnjudged.
MarkerReading read_marker(const cv::Mat& bgr, const cv::Rect2f& box, double field_hue_deg,
                          const TeamConfig& cfg);

/// Adds one view to `e`: kMarked and kPlain views count, others are ignored.
void add_view(TeamEvidence& e, MarkerStatus s, const TeamConfig& cfg);

/// The verdict of `e`: kOpponent when marked_share >= opponent_share, kOwn when <=
/// own_share, after min_views judged views; kUnknown otherwise or when disabled.
TeamVerdict judge_team(const TeamEvidence& e, const TeamConfig& cfg);

const char* to_string(MarkerStatus s);
const char* to_string(TeamVerdict v);

}  // namespace twinsight::team
