// What the live view draws of one frame: a slim copy of the pipeline's
// per-frame result (pipeline::FrameOutput) without the tracklets' history
// buffers, so that copying it on the pipeline thread costs microseconds.
// Plain data; thread-compatible (made on the pipeline thread, moved to the
// view thread).
#pragma once
#include <cstdint>
#include <opencv2/core/types.hpp>
#include <vector>

#include "twinsight/core/observation.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/pipeline/frame_processor.hpp"
#include "twinsight/track/tracklet.hpp"

namespace twinsight::view {

/// One tracklet as drawn: its current box and, when it was detected this
/// frame, the associated observation (seen heading, foot point, ground point).
struct TrackletMark {
  int id = -1;
  track::TrackletState state = track::TrackletState::kTentative;
  cv::Rect2f box;         ///< Filtered box, pixels.
  bool detected = false;  ///< A detection was associated this frame (obs valid).
  Observation obs;
};

struct Scene {
  std::uint64_t seq = 0;                  ///< Frame::seq.
  TimeNs stamp_ns = 0;                    ///< Frame stamp.
  std::vector<Observation> observations;  ///< Every detection of the frame.
  std::vector<TrackletMark> tracklets;
  std::vector<ident::RobotEstimate> robots;  ///< One per configured robot, by id.
};

/// Overwrites `scene` with `out` (reusing its vectors' capacity).
void fill_scene(const pipeline::FrameOutput& out, std::uint64_t seq, Scene& scene);

}  // namespace twinsight::view
