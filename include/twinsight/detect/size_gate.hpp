// Size plausibility of a detection from the camera pose: an upright robot standing
// where its box bottom meets the ground must reach up to the box top. The gate
// rejects boxes far too short for where they stand (the ball with a robot's feet
// above it, a field mark) or far too tall (a person, a goal post), whatever the
// venue, because the only constants are the robot's own height range.
// Pure; thread-compatible.
#pragma once
#include <cstdint>

#include <opencv2/core/types.hpp>

#include "twinsight/config/schema.hpp"
#include "twinsight/geometry/camera.hpp"

namespace twinsight::detect {

/// Config section `size_gate:` (all keys optional).
struct SizeGateConfig {
  bool enabled = true;         ///< `enabled`: false keeps every detection.
  double min_height_m = 0.6;   ///< `min_height_m`: shortest upright robot box, m.
  double max_height_m = 1.2;   ///< `max_height_m`: tallest, m.
  double border_px = 2.0;      ///< `border_px`: a box this close to the top or bottom image
                               ///< edge is cut off there and not judged, px.
};

/// Reads the `size_gate:` mapping (range-checked; min_height_m < max_height_m) and
/// calls m.finish(). Throws config::ConfigError naming the key and value.
SizeGateConfig parse_size_gate_config(const config::Map& m);
/// The `size_gate:` section's keys.
const config::Section<SizeGateConfig>& size_gate_config_schema();

enum class BoxSize : std::uint8_t {
  kPlausible,  ///< Its implied height lies within [min_height_m, max_height_m].
  kTooShort,   ///< Rejected: lower than min_height_m.
  kTooTall,    ///< Rejected: higher than max_height_m.
  kNotJudged,  ///< Kept: gate off, box cut by the image's top or bottom edge, or its
               ///< bottom at or above the horizon (no ground distance).
};
const char* to_string(BoxSize s);

/// The implied height of `box` (camera.upright_height_m of its bottom and top centre)
/// against the config's range. `image_height_px` locates the bottom edge.
BoxSize judge_box_size(const cv::Rect2f& box, const geometry::CameraModel& camera,
                       int image_height_px, const SizeGateConfig& cfg);

}  // namespace twinsight::detect
