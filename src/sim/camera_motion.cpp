#include "twinsight/sim/camera_motion.hpp"

#include <cmath>

#include "twinsight/core/angle.hpp"

namespace twinsight::sim {

CameraMotionConfig parse_camera_motion(const config::Map& m) {
  CameraMotionConfig c;
  c.enabled = true;
  m.read("pan_amplitude_deg", c.pan_amplitude_deg, 0.0, 90.0);
  m.read("pan_period_s", c.pan_period_s, 0.5, 600.0);
  m.read("tilt_amplitude_deg", c.tilt_amplitude_deg, 0.0, 20.0);
  m.read("tilt_period_s", c.tilt_period_s, 0.5, 600.0);
  m.read("walk_speed_mps", c.walk_speed_mps, 0.0, 1.5);
  m.read("walk_heading_deg", c.walk_heading_deg, -360.0, 360.0);
  m.read("walk_distance_m", c.walk_distance_m, 0.1, 20.0);
  m.read("sway_amplitude_m", c.sway_amplitude_m, 0.0, 0.2);
  m.read("bob_amplitude_m", c.bob_amplitude_m, 0.0, 0.1);
  m.read("step_period_s", c.step_period_s, 0.2, 2.0);
  m.finish();
  return c;
}

ObserverPose observer_at(const ObserverPose& base, const CameraMotionConfig& m, double t_s) {
  if (!m.enabled) return base;
  ObserverPose p = base;
  p.heading_rad = wrap_angle(base.heading_rad + deg_to_rad(m.pan_amplitude_deg) *
                                                    std::sin(kTwoPi * t_s / m.pan_period_s));
  p.cam_pitch_rad = base.cam_pitch_rad +
                    deg_to_rad(m.tilt_amplitude_deg) * std::sin(kTwoPi * t_s / m.tilt_period_s);
  const double dir = deg_to_rad(m.walk_heading_deg);
  double s = 0.0;  // along the walking line: a triangle wave 0 .. walk_distance_m
  if (m.walk_speed_mps > 0.0) {
    const double d = m.walk_distance_m;
    const double u = std::fmod(t_s * m.walk_speed_mps, 2.0 * d);
    s = u <= d ? u : 2.0 * d - u;
  }
  const double sway = m.sway_amplitude_m * std::sin(kPi * t_s / m.step_period_s);
  p.x_m = base.x_m + s * std::cos(dir) - sway * std::sin(dir);
  p.y_m = base.y_m + s * std::sin(dir) + sway * std::cos(dir);
  p.cam_height_m = base.cam_height_m + m.bob_amplitude_m * std::sin(kTwoPi * t_s / m.step_period_s);
  return p;
}

}  // namespace twinsight::sim
