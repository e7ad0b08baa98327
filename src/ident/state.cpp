#include "twinsight/ident/state.hpp"

#include <algorithm>

#include "twinsight/ident/rules.hpp"

namespace twinsight::ident {

bool BindingGuard::admit(int robot_id, int chosen_tracklet, int current_tracklet) {
  if (chosen_tracklet < 0 || chosen_tracklet == current_tracklet) {
    pending_.erase(robot_id);
    return true;
  }
  auto& p = pending_[robot_id];
  if (p.first != chosen_tracklet) p = {chosen_tracklet, 0};
  if (++p.second >= confirm_frames_) {
    pending_.erase(robot_id);
    return true;
  }
  return false;
}

void EncounterLog::forget_gone(const std::vector<track::Tracklet>& alive) {
  std::erase_if(last_ns_, [&alive](const auto& e) { return !tracklet_alive(alive, e.first); });
}

void EncounterLog::record(const std::vector<const track::Tracklet*>& rows, double overlap,
                          TimeNs stamp) {
  for (std::size_t a = 0; a < rows.size(); ++a) {
    for (std::size_t b = a + 1; b < rows.size(); ++b) {
      if (boxes_meet(rows[a]->box, rows[b]->box, overlap)) {
        last_ns_[rows[a]->id] = stamp;
        last_ns_[rows[b]->id] = stamp;
      }
    }
  }
}

std::optional<TimeNs> EncounterLog::since(int tracklet_id) const {
  const auto it = last_ns_.find(tracklet_id);
  if (it == last_ns_.end()) return std::nullopt;
  return it->second;
}

bool tracklet_alive(const std::vector<track::Tracklet>& tracklets, int tracklet_id) {
  return std::any_of(tracklets.begin(), tracklets.end(),
                     [tracklet_id](const track::Tracklet& t) { return t.id == tracklet_id; });
}

}  // namespace twinsight::ident
