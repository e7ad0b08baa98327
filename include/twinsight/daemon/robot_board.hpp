// What the camera last made of each robot, for the operator (the status sample, the live
// view's /status.json and its robot panel): per robot id, the label state of the newest
// frame, the stamp of the last frame that showed it and where it was. publish() is called by
// the pipeline thread once per frame, snapshot() by the Asio thread; thread-safe (one mutex,
// held for a copy of a few entries).
#pragma once
#include <mutex>
#include <optional>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/ident/identifier.hpp"

namespace twinsight::daemon {

/// One robot as last published (plain data).
struct RobotSighting {
  int robot_id = 0;
  ident::IdState state = ident::IdState::kLost;  ///< In the newest frame.
  TimeNs last_seen_ns = 0;  ///< Frame stamp (CLOCK_MONOTONIC) of the last bound detection; 0 never.
  double x_m = 0.0, y_m = 0.0;  ///< Filtered ground position then, observer frame.
};

/// A sighting as the operator reads it at one instant.
struct RobotSeen {
  int robot_id = 0;
  ident::IdState state = ident::IdState::kLost;
  std::optional<double> seen_age_ms;  ///< now - last_seen_ns, >= 0; nullopt: never seen.
  double x_m = 0.0, y_m = 0.0;
};

/// The figures of `s` at now_ns (pure).
RobotSeen seen_at(const RobotSighting& s, TimeNs now_ns);

class RobotBoard {
 public:
  /// The identifier's robots of one frame: each replaces its id's entry; its position is kept
  /// from the last frame that saw it. Ids not in `robots` keep their entries.
  void publish(const std::vector<ident::RobotEstimate>& robots);
  /// Every robot published so far, ascending by id.
  [[nodiscard]] std::vector<RobotSighting> snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::vector<RobotSighting> robots_;  ///< Sorted by robot_id.
};

}  // namespace twinsight::daemon
