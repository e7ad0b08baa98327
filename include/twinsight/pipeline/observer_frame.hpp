// The camera pose and observer heading for one frame, from the observer's state sampled at
// the frame's capture stamp (net::ObserverStore::sample_at). Pure; thread-compatible.
//
// Rules (every fallback is flagged in ObserverPose::inputs, never silent):
//   camera:  head joints fresh -> kinematic chain (trunk angles when fresh, else the chain's
//            nominal posture, and the trunk flagged stale/missing);
//            otherwise the camera section's static pose (kInputsStaticCamera).
//   heading: own heading fresh -> it; else the field pose's theta when fresh; else
//            camera.observer_heading_rad (heading flagged stale/missing).
//   field:   field pose fresh -> field frame; otherwise egocentric only.
// A fixed camera (observer.mode static) has every input kNotUsed and the static camera.
#pragma once
#include "twinsight/geometry/camera.hpp"
#include "twinsight/geometry/kinematics.hpp"
#include "twinsight/net/observer_state.hpp"
#include "twinsight/pipeline/pose_builder.hpp"

namespace twinsight::pipeline {

/// What one frame uses. Plain data.
struct ObserverFrame {
  geometry::CameraPose camera;  ///< For FrameProcessor::set_camera_pose.
  double heading_rad = 0.0;     ///< The observer's absolute heading, ditto.
  ObserverPose observer;        ///< For build_pose_packet (flags, field pose, offsets).
};

pose::InputState to_input_state(net::InputStatus s);

/// A walking robot's frame (observer.mode state).
ObserverFrame resolve_observer_frame(const net::ObserverSample& s,
                                     const geometry::CameraConfig& camera,
                                     const geometry::KinematicChainConfig& chain);

/// A fixed camera's frame (observer.mode static): the camera section, every input kNotUsed.
ObserverFrame static_observer_frame(const geometry::CameraConfig& camera);

}  // namespace twinsight::pipeline
