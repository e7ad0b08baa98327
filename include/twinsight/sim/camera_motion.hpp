// A moving observer camera: the head pans and tilts, the observer walks back
// and forth along a line, with lateral sway and vertical bob of the gait.
// Scenario key block `camera_motion:` (docs/sim.md); absent = a static camera
// (existing scenarios render unchanged). Pure; thread-compatible.
#pragma once
#include "twinsight/config/reader.hpp"
#include "twinsight/sim/camera.hpp"

namespace twinsight::sim {

struct CameraMotionConfig {
  bool enabled = false;            ///< True when the scenario has a camera_motion block.
  double pan_amplitude_deg = 0.0;  ///< Head yaw: heading + A sin(2 pi t / period).
  double pan_period_s = 8.0;
  double tilt_amplitude_deg = 0.0;  ///< Head pitch: pitch + A sin(2 pi t / period).
  double tilt_period_s = 5.0;
  double walk_speed_mps = 0.0;    ///< Back and forth between the start and walk_distance_m.
  double walk_heading_deg = 0.0;  ///< Walking direction, field frame.
  double walk_distance_m = 2.0;
  double sway_amplitude_m = 0.0;  ///< Lateral, one period per two steps.
  double bob_amplitude_m = 0.0;   ///< Vertical, one period per step.
  double step_period_s = 0.55;
};

/// Reads the keys of a camera_motion block (sets enabled); throws ConfigError.
CameraMotionConfig parse_camera_motion(const config::Map& m);

/// The observer pose at time `t_s` (0 = the sequence start) from the static `base`.
ObserverPose observer_at(const ObserverPose& base, const CameraMotionConfig& m, double t_s);

}  // namespace twinsight::sim
