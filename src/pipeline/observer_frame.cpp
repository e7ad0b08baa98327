#include "twinsight/pipeline/observer_frame.hpp"

#include <utility>

namespace twinsight::pipeline {
namespace {

using net::InputStatus;
using net::ObserverInput;

std::uint16_t input_bits(const net::ObserverSample& s) {
  std::uint16_t bits = 0;
  const std::pair<ObserverInput, pose::ObserverInputBit> map[] = {
      {ObserverInput::kHeading, pose::ObserverInputBit::kHeading},
      {ObserverInput::kHeadJoints, pose::ObserverInputBit::kHeadJoints},
      {ObserverInput::kTrunk, pose::ObserverInputBit::kTrunk},
      {ObserverInput::kFieldPose, pose::ObserverInputBit::kFieldPose}};
  for (const auto& [input, bit] : map) {
    bits = pose::with_input_state(bits, bit, to_input_state(s.of(input)));
  }
  return bits;
}

}  // namespace

pose::InputState to_input_state(net::InputStatus s) {
  switch (s) {
    case InputStatus::kFresh: return pose::InputState::kFresh;
    case InputStatus::kStale: return pose::InputState::kStale;
    case InputStatus::kMissing: break;
  }
  return pose::InputState::kMissing;
}

ObserverFrame static_observer_frame(const geometry::CameraConfig& camera) {
  ObserverFrame f;
  f.camera = camera.pose();
  f.heading_rad = camera.observer_heading_rad;
  f.observer.heading_known = true;  // the fixed camera's configured heading
  f.observer.heading_rad = camera.observer_heading_rad;
  f.observer.inputs = pose::kInputsStaticCamera;  // every input kNotUsed (0)
  return f;
}

ObserverFrame resolve_observer_frame(const net::ObserverSample& s,
                                     const geometry::CameraConfig& camera,
                                     const geometry::KinematicChainConfig& chain) {
  ObserverFrame f;
  f.observer.inputs = input_bits(s);
  const net::ObserverValues& v = s.values;
  if (s.of(ObserverInput::kHeadJoints) == InputStatus::kFresh) {
    geometry::ChainInput in = geometry::nominal_input(chain, v.pan_rad, v.tilt_rad);
    if (s.of(ObserverInput::kTrunk) == InputStatus::kFresh) {
      in.trunk_pitch_rad = v.trunk_pitch_rad;
      in.trunk_roll_rad = v.trunk_roll_rad;
    }
    const geometry::ChainPose cp = geometry::camera_pose_from_chain(chain, in);
    f.camera = cp.camera;
    f.observer.camera_offset_x_m = cp.offset_x_m;
    f.observer.camera_offset_y_m = cp.offset_y_m;
  } else {
    f.camera = camera.pose();
    f.observer.inputs |= pose::kInputsStaticCamera;
  }
  const bool field = s.of(ObserverInput::kFieldPose) == InputStatus::kFresh;
  if (s.of(ObserverInput::kHeading) == InputStatus::kFresh) {
    f.heading_rad = v.heading_rad;
    f.observer.heading_known = true;
  } else if (field) {
    f.heading_rad = v.field_theta_rad;
    f.observer.heading_known = true;
  } else {
    f.heading_rad = camera.observer_heading_rad;  // flagged: heading stale/missing
  }
  f.observer.heading_rad = f.heading_rad;
  if (field) {
    f.observer.field_pose_known = true;
    f.observer.field_x_m = v.field_x_m;
    f.observer.field_y_m = v.field_y_m;
    f.observer.heading_rad = v.field_theta_rad;  // the field frame's own yaw for the transform
    if (v.has_field_cov) f.observer.field_cov = v.field_cov;
  }
  return f;
}

}  // namespace twinsight::pipeline
