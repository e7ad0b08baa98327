// What the vision stages make of one detected robot in one frame. Plain data,
// filled stage by stage (detector -> heading -> foot -> ground projection);
// consumed by the tracker. Thread-compatible.
#pragma once
#include <cstdint>
#include <opencv2/core/types.hpp>

#include "twinsight/core/team.hpp"

namespace twinsight {

enum class FootStatus : std::uint8_t {
  kNotComputed,  ///< Foot stage did not run.
  kSegmented,    ///< Lowest non-green row found by the green scan.
  kBoxBottom,    ///< Fell back to the box bottom: field colour unreliable, no robot row,
                 ///< or the row found implausibly far above the box bottom.
};

enum class GroundStatus : std::uint8_t {
  kNotComputed,
  kValid,         ///< Ray hit the ground plane in front of the camera.
  kAboveHorizon,  ///< Ray does not hit the ground; ground_xy_m is meaningless.
};

struct Observation {
  cv::Rect2f box;                 ///< Detector box, pixels.
  float score = 0.0F;             ///< Detector confidence (cascade score), unitless.
  // Heading (relative to the camera ray, docs/heading_foot_geometry.md).
  bool has_heading = false;
  double rel_heading_rad = 0.0;   ///< rho, wrapped to (-pi, pi].
  double heading_confidence = 0.0;///< In [0, 1]; 0 = no information.
  // Foot point and its ground projection.
  FootStatus foot_status = FootStatus::kNotComputed;
  cv::Point2f foot_px;            ///< Bottom pixel of the robot, (u, v).
  GroundStatus ground_status = GroundStatus::kNotComputed;
  cv::Point2d ground_xy_m;        ///< Observer frame: x forward, y left, metres.
  double bearing_rad = 0.0;       ///< atan2(y, x) of ground_xy_m.
  /// psi-hat = wrap(rho + psi_obs + bearing), field frame; valid when
  /// has_heading and ground_status == kValid.
  double abs_heading_rad = 0.0;
  // Team colour marker of the shoulder band (team/marker.hpp).
  MarkerStatus marker_status = MarkerStatus::kNotMeasured;
  float marker_fraction = 0.0F;  ///< Band share of marker-coloured pixels, [0, 1].
};

}  // namespace twinsight
