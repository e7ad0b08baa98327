// The identifier's state between frames, as plain types: what it remembers of each
// robot (RobotMemory), the long-term heading evidence of a (tracklet, robot) pair
// (Evidence), the confirmation of new bindings (BindingGuard) and the encounters of
// tracklets (EncounterLog). docs/identification.md names the rule each one serves.
//
// Threading: owned by the pipeline thread with the Identifier that holds them
// (thread-compatible); no clocks, no randomness.
#pragma once
#include <cstdint>
#include <map>
#include <opencv2/core/types.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/track/tracklet.hpp"

namespace twinsight::ident {

enum class IdState : std::uint8_t {
  kIdentified,    ///< Bound to a tracklet detected this frame; stream fresh.
  kPositionOnly,  ///< Bound to a tracklet detected this frame; stream stale (no heading check).
  kPredicted,     ///< Not seen this frame (occluded / tracklet only predicted); position predicted.
  kLost,          ///< Not seen for longer than label_memory_s (or never).
};

const char* to_string(IdState s);

/// What the identifier remembers of one robot (one column of G).
struct RobotMemory {
  int tracklet_id = -1;  ///< Bound tracklet, -1 none.
  bool has_pixel = false;
  cv::Point2f pixel_px;  ///< R_pos: pixel position last assigned.
  bool has_ground = false;
  cv::Point2d ground_xy_m;  ///< Low-pass filtered ground position, observer frame, m.
  cv::Point2d velocity_m_s;  ///< Low-pass filtered ground velocity, m/s.
  TimeNs filter_stamp_ns = 0;  ///< Stamp of the last filter update.
  TimeNs last_seen_ns = 0;     ///< Stamp of the last frame with a bound detection.
  bool seen = false;           ///< last_seen_ns is set.
  double heading_rad = 0.0;    ///< Reported heading (broadcast, else seen, else last).
  double confidence = 0.0;     ///< [0, 1], of the current or last binding.
  IdState state = IdState::kLost;
  bool has_broadcast = false;
  double broadcast_heading_rad = 0.0;  ///< Last fresh R_rot[1], rad.
};

/// Long-term heading evidence of one (tracklet, robot) pair: exponentially decaying sums
/// over the buffer slots that are final (evidence_delay_ms old), each slot counted once.
struct Evidence {
  TimeNs consumed_ns = 0;  ///< Slots up to this stamp are in the sums.
  TimeNs last_ns = 0;      ///< Stamp of the newest pair in the sums (0: none yet).
  double sum_w = 0.0;      ///< Decayed sum of weights.
  double sum_wd = 0.0;     ///< Decayed sum of weight * capped error, rad.
  double count = 0.0;      ///< Decayed number of pairs.
};

/// The confirmation rule (bind_confirm_frames): a robot takes a different tracklet only
/// after the assignment chose that tracklet `confirm_frames` frames in a row.
class BindingGuard {
 public:
  explicit BindingGuard(int confirm_frames = 1) : confirm_frames_(confirm_frames) {}

  /// One frame's choice for `robot_id`: `chosen_tracklet` (-1 none) while it is bound to
  /// `current_tracklet` (-1 none). True when the choice stands: no new binding, or one
  /// chosen confirm_frames frames in a row; false while a new binding waits.
  bool admit(int robot_id, int chosen_tracklet, int current_tracklet);

 private:
  int confirm_frames_;
  std::map<int, std::pair<int, int>> pending_;  ///< robot -> (tracklet, frames chosen).
};

/// The encounters of tracklets (encounter_overlap): the stamp of each tracklet's last
/// encounter, kept until heading pairs seen afterwards confirm its binding.
class EncounterLog {
 public:
  /// Forgets the tracklets not in `alive`.
  void forget_gone(const std::vector<track::Tracklet>& alive);
  /// Records at `stamp` every pair of `rows` whose boxes meet (boxes_meet()).
  void record(const std::vector<const track::Tracklet*>& rows, double overlap, TimeNs stamp);
  /// The stamp of tracklet `tracklet_id`'s last unconfirmed encounter, if any.
  [[nodiscard]] std::optional<TimeNs> since(int tracklet_id) const;
  /// The binding of `tracklet_id` is confirmed: its encounter is over.
  void confirm(int tracklet_id) { last_ns_.erase(tracklet_id); }

 private:
  std::map<int, TimeNs> last_ns_;  ///< tracklet id -> last encounter stamp.
};

/// True when a tracklet with id `tracklet_id` is in `tracklets`.
bool tracklet_alive(const std::vector<track::Tracklet>& tracklets, int tracklet_id);

}  // namespace twinsight::ident
