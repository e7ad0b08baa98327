#include "twinsight/pipeline/pose_builder.hpp"

#include <algorithm>
#include <cmath>

namespace twinsight::pipeline {

pose::PosePacket build_pose_packet(const FrameOutput& out, const ObserverPose& observer) {
  pose::PosePacket p;
  p.stamp_ns = out.stamp_ns;
  if (observer.field_pose_known) p.flags |= pose::kObserverPoseKnown;
  if (observer.heading_known || observer.field_pose_known) p.flags |= pose::kObserverHeadingKnown;
  p.observer_field_x_m = static_cast<float>(observer.field_x_m);
  p.observer_field_y_m = static_cast<float>(observer.field_y_m);
  p.observer_field_heading_rad = static_cast<float>(observer.heading_rad);
  p.inputs = observer.inputs;
  if (observer.field_pose_known) {
    p.frame = pose::PoseFrame::kField;
    p.observer_cov_xx_m2 = static_cast<float>(observer.field_cov[0]);
    p.observer_cov_xy_m2 = static_cast<float>(observer.field_cov[1]);
    p.observer_cov_yy_m2 = static_cast<float>(observer.field_cov[3]);
    p.observer_cov_theta_rad2 = static_cast<float>(observer.field_cov[5]);
  }
  const double c = std::cos(observer.heading_rad);
  const double s = std::sin(observer.heading_rad);
  for (const ident::RobotEstimate& r : out.robots) {
    if (r.state == ident::IdState::kLost || r.robot_id < 0 || r.robot_id > 254) continue;
    if (p.robots.size() >= pose::kMaxRobots) break;
    pose::RobotPose rp;
    rp.robot_id = static_cast<std::uint8_t>(r.robot_id);
    rp.state = pose::kHeadingValid | pose::kVelocityValid;
    switch (r.state) {
      case ident::IdState::kIdentified: rp.state |= pose::kVisible | pose::kHeadingIdentified; break;
      case ident::IdState::kPositionOnly: rp.state |= pose::kVisible | pose::kPositionOnly; break;
      case ident::IdState::kPredicted: rp.state |= pose::kPredicted; break;
      case ident::IdState::kLost: break;
    }
    // Relative to the observer robot: the camera's ground point plus the camera's offset.
    const double gx = r.ground_xy_m.x + observer.camera_offset_x_m;
    const double gy = r.ground_xy_m.y + observer.camera_offset_y_m;
    rp.x_m = static_cast<float>(gx);
    rp.y_m = static_cast<float>(gy);
    if (observer.field_pose_known) {
      rp.state |= pose::kFieldPositionValid;
      rp.field_x_m = static_cast<float>(observer.field_x_m + c * gx - s * gy);
      rp.field_y_m = static_cast<float>(observer.field_y_m + s * gx + c * gy);
    }
    rp.heading_rad = static_cast<float>(r.heading_rad);
    rp.vx_m_s = static_cast<float>(r.velocity_m_s.x);
    rp.vy_m_s = static_cast<float>(r.velocity_m_s.y);
    // Position uncertainty: grows with distance (ground projection) and time unseen.
    const double dist = std::hypot(r.ground_xy_m.x, r.ground_xy_m.y);
    const double age_s = r.last_seen_ns > 0 ? std::max(0.0, to_seconds(out.stamp_ns - r.last_seen_ns)) : 0.0;
    const double sigma = 0.03 * dist + 0.5 * age_s + 0.05;
    rp.cov_xx_m2 = rp.cov_yy_m2 = static_cast<float>(sigma * sigma);
    rp.confidence = static_cast<float>(std::clamp(r.confidence, 0.0, 1.0));
    rp.age_ms = static_cast<std::uint32_t>(std::min(age_s * 1e3, 4.0e9));
    p.robots.push_back(rp);
  }
  return p;
}

}  // namespace twinsight::pipeline
