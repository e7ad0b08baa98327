// Tracklet: one visually tracked robot (no identity). Plain data, made and
// owned by track::Tracker on the pipeline thread; read by ident::Identifier.
#pragma once
#include <cstdint>
#include <deque>
#include <opencv2/core/types.hpp>

#include "twinsight/core/observation.hpp"
#include "twinsight/core/time.hpp"

namespace twinsight::track {

enum class TrackletState : std::uint8_t {
  kTentative,  ///< Lazy initialisation: not yet persisted for min_hits frames.
  kConfirmed,  ///< Matched recently; reported.
  kLost,       ///< Missed detections; kept alive (lazy deletion), predicted only.
  kDeleted,    ///< Missed too long; removed at the end of the update.
};

/// One buffer slot: the tracklet at one frame.
struct TrackletSample {
  TimeNs stamp_ns = 0;
  bool detected = false;  ///< A detection was associated in this frame.
  cv::Point2f pos_px;     ///< Filtered box centre (T_pos).
  Observation obs;        ///< The associated detection (valid when detected).
  int obs_index = -1;     ///< Its index in that frame's update() input (-1 when not detected).
};

struct Tracklet {
  int id = -1;  ///< Unique per tracker instance, increasing from 0.
  TrackletState state = TrackletState::kTentative;
  cv::Rect2f box;          ///< Current (filtered centre, last size) box, pixels.
  cv::Point2f pos_px;      ///< Filtered centre.
  cv::Point2f vel_px_s;    ///< Filtered velocity, px/s.
  int hits = 0;            ///< Frames with an associated detection.
  int misses = 0;          ///< Consecutive frames without one.
  int age_frames = 0;      ///< Frames since creation.
  /// Index 0 is the newest slot (the paper's index 1); at most buffer_length_frames.
  std::deque<TrackletSample> history;
  /// Its team by colour marker, set by the chain after each tracker update
  /// (pipeline::FrameProcessor, team::TeamBank); kUnknown from the tracker itself.
  TeamVerdict team = TeamVerdict::kUnknown;
};

}  // namespace twinsight::track
