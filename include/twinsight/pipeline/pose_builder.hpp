// Turns the identifier's per-robot estimates of one frame into the fused-pose
// packet (docs/pose_packet.md). Pure; thread-compatible. Only robots the
// identifier reports as identified, position-only or predicted are sent:
// never made-up poses.
#pragma once
#include <array>
#include <cstdint>

#include "twinsight/pipeline/frame_processor.hpp"
#include "twinsight/pose/pose_wire.hpp"

namespace twinsight::pipeline {

/// What the frame knew of the observer itself. Plain data.
struct ObserverPose {
  bool field_pose_known = false;  ///< x/y/heading of the observer in the field frame.
  bool heading_known = false;
  double field_x_m = 0.0, field_y_m = 0.0, heading_rad = 0.0;
  /// Field-pose covariance, upper triangle of (x, y, theta): xx, xy, xtheta, yy, ytheta,
  /// thetatheta (m^2, m rad, rad^2); zeros when not sent.
  std::array<double, 6> field_cov{};
  /// pose::InputState per pose::ObserverInputBit, | pose::kInputsStaticCamera.
  std::uint16_t inputs = pose::kInputsStaticCamera;
  /// Ground point below the camera in the observer frame (from the kinematic chain; 0 for a
  /// static camera): added to the camera's ground points (x_m, y_m and the field transform).
  double camera_offset_x_m = 0.0, camera_offset_y_m = 0.0;
};

/// seq is left 0 (the sender assigns it); team and observer ids come from the sender too.
/// Field positions (frame kField) only with observer.field_pose_known:
///   x_m, y_m = ground_xy + camera_offset; field = observer_xy + R(heading) * (x_m, y_m).
pose::PosePacket build_pose_packet(const FrameOutput& out, const ObserverPose& observer);

}  // namespace twinsight::pipeline
