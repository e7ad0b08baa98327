// The identifier's view of the broadcast headings (docs/identification.md, "Inputs").
//
// The daemon adapts net::HeadingStore to this interface; tests script it.
// Contract for implementations:
//  - robots() lists only the configured team (the heading receiver drops
//    datagrams from unknown senders before they reach the store); the
//    identifier additionally ignores ids outside IdentifierConfig::robot_ids
//    when that list is set.
//  - heading_at() returns the robot's absolute heading psi (field frame, rad,
//    wrapped to (-pi, pi]) at LOCAL time t, i.e. with the network latency and
//    clock offset already compensated; std::nullopt when the stream does not
//    cover t (no data, or t too far from the nearest samples).
//  - is_stale() is true when no fresh datagram arrived from the robot by `now`.
// Threading: called only from the pipeline thread (the thread that owns the
// Identifier); implementations need not be thread-safe.
#pragma once
#include <optional>
#include <vector>

#include "twinsight/core/time.hpp"

namespace twinsight::ident {

class HeadingLookup {
 public:
  virtual ~HeadingLookup();
  /// Robot ids that may be identified (configured team), any order.
  [[nodiscard]] virtual std::vector<int> robots() const = 0;
  /// Absolute heading psi, rad, at local time t (latency already compensated).
  [[nodiscard]] virtual std::optional<double> heading_at(int robot_id, TimeNs t) const = 0;
  /// True when the robot's stream is stale (no fresh heading) at `now`.
  [[nodiscard]] virtual bool is_stale(int robot_id, TimeNs now) const = 0;
};

}  // namespace twinsight::ident
