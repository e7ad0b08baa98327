#include "twinsight/daemon/robot_board.hpp"

#include <algorithm>

namespace twinsight::daemon {

RobotSeen seen_at(const RobotSighting& s, TimeNs now_ns) {
  RobotSeen r;
  r.robot_id = s.robot_id;
  r.state = s.state;
  r.x_m = s.x_m;
  r.y_m = s.y_m;
  if (s.last_seen_ns != 0) {
    r.seen_age_ms = static_cast<double>(std::max<TimeNs>(0, now_ns - s.last_seen_ns)) * 1e-6;
  }
  return r;
}

void RobotBoard::publish(const std::vector<ident::RobotEstimate>& robots) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const ident::RobotEstimate& e : robots) {
    if (e.robot_id < 0) continue;
    auto it = std::lower_bound(robots_.begin(), robots_.end(), e.robot_id,
                               [](const RobotSighting& s, int id) { return s.robot_id < id; });
    if (it == robots_.end() || it->robot_id != e.robot_id) {
      it = robots_.insert(it, RobotSighting{e.robot_id});
    }
    it->state = e.state;
    if (e.last_seen_ns > it->last_seen_ns) {  // seen in this frame: a new position
      it->last_seen_ns = e.last_seen_ns;
      it->x_m = e.ground_xy_m.x;
      it->y_m = e.ground_xy_m.y;
    }
  }
}

std::vector<RobotSighting> RobotBoard::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return robots_;
}

}  // namespace twinsight::daemon
