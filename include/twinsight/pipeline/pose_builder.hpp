// Turns the identifier's per-robot estimates of one frame into the fused-pose
// packet (docs/pose_packet.md). Pure; thread-compatible. Only robots the
// identifier reports as identified, position-only or predicted are sent:
// never made-up poses.
#pragma once
#include <cstdint>

#include "twinsight/pipeline/frame_processor.hpp"
#include "twinsight/pose/pose_wire.hpp"

namespace twinsight::pipeline {

struct ObserverPose {
  bool field_pose_known = false;  ///< x/y/heading of the observer in the field frame.
  bool heading_known = false;
  double field_x_m = 0.0, field_y_m = 0.0, heading_rad = 0.0;
};

/// seq is left 0 (the sender assigns it); team and observer ids come from the sender too.
pose::PosePacket build_pose_packet(const FrameOutput& out, const ObserverPose& observer);

}  // namespace twinsight::pipeline
