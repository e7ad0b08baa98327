// The team evidence of every live tracklet, keyed by tracklet id: one view per
// frame in which the tracklet's detection was read (team/marker.hpp), a verdict on
// demand, entries of dead tracklets dropped.
// Owned by the pipeline thread (thread-compatible).
#pragma once
#include <unordered_map>
#include <vector>

#include "twinsight/core/team.hpp"
#include "twinsight/team/marker.hpp"

namespace twinsight::team {

class TeamBank {
 public:
  explicit TeamBank(const TeamConfig& cfg = {}) : cfg_(cfg) {}
  void set_config(const TeamConfig& cfg) { cfg_ = cfg; }

  /// Adds the view `s` of tracklet `tracklet_id` (kMarked and kPlain count).
  void observe(int tracklet_id, MarkerStatus s);
  /// The tracklet's verdict (kUnknown for an id never observed).
  [[nodiscard]] TeamVerdict verdict(int tracklet_id) const;
  /// Drops every tracklet not in `live_ids`.
  void retain(const std::vector<int>& live_ids);
  [[nodiscard]] std::size_t size() const { return evidence_.size(); }

 private:
  TeamConfig cfg_;
  std::unordered_map<int, TeamEvidence> evidence_;
};

}  // namespace twinsight::team
