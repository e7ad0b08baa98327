#include "twinsight/team/team_bank.hpp"

#include <algorithm>

namespace twinsight::team {

void TeamBank::observe(int tracklet_id, MarkerStatus s) {
  // add_view ignores unjudged views; an entry without judged views judges kUnknown.
  add_view(evidence_[tracklet_id], s, cfg_);
}

TeamVerdict TeamBank::verdict(int tracklet_id) const {
  const auto it = evidence_.find(tracklet_id);
  return it == evidence_.end() ? TeamVerdict::kUnknown : judge_team(it->second, cfg_);
}

void TeamBank::retain(const std::vector<int>& live_ids) {
  for (auto it = evidence_.begin(); it != evidence_.end();) {
    const bool live = std::find(live_ids.begin(), live_ids.end(), it->first) != live_ids.end();
    it = live ? std::next(it) : evidence_.erase(it);
  }
}

}  // namespace twinsight::team
