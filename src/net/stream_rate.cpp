#include "twinsight/net/stream_rate.hpp"

#include <algorithm>
#include <vector>

namespace twinsight::net {

double window_rate_hz(std::span<const TimeNs> stamps, TimeNs since_ns, TimeNs now_ns,
                      TimeNs window_ns) {
  const TimeNs from = std::max(now_ns - window_ns, since_ns);
  if (now_ns <= from) return 0.0;
  const auto lo = std::upper_bound(stamps.begin(), stamps.end(), from);
  const auto hi = std::upper_bound(stamps.begin(), stamps.end(), now_ns);
  const auto n = hi > lo ? hi - lo : 0;
  return static_cast<double>(n) / to_seconds(now_ns - from);
}

const char* to_string(StreamState s) {
  switch (s) {
    case StreamState::kNeverHeard:
      return "never";
    case StreamState::kFresh:
      return "fresh";
    case StreamState::kStale:
      return "stale";
  }
  return "?";
}

StreamState stream_state(TimeNs newest_ns, TimeNs now_ns, double stale_after_ms) {
  if (newest_ns == 0) return StreamState::kNeverHeard;
  return static_cast<double>(now_ns - newest_ns) * 1e-6 > stale_after_ms ? StreamState::kStale
                                                                         : StreamState::kFresh;
}

StreamWindow::StreamWindow(TimeNs window_ns, std::size_t max_stamps)
    : window_ns_(window_ns), max_stamps_(std::max<std::size_t>(1, max_stamps)) {}

void StreamWindow::add(TimeNs recv_ns) {
  if (!stamps_.empty()) recv_ns = std::max(recv_ns, stamps_.back());
  if (first_ns_ == 0) first_ns_ = recv_ns;
  ++total_;
  stamps_.push_back(recv_ns);
  // Stamps older than the window are no longer needed; the cap lets go of in-window ones.
  while (!stamps_.empty() &&
         (stamps_.front() <= recv_ns - window_ns_ || stamps_.size() > max_stamps_)) {
    if (stamps_.size() > max_stamps_) last_dropped_ns_ = stamps_.front();
    stamps_.pop_front();
  }
}

HeadingStream StreamWindow::at(int robot_id, TimeNs now_ns, double stale_after_ms) const {
  HeadingStream h;
  h.robot_id = robot_id;
  h.headings = total_;
  const TimeNs newest = newest_ns();
  h.state = stream_state(newest, now_ns, stale_after_ms);
  if (newest == 0) return h;
  h.age_ms = static_cast<double>(std::max<TimeNs>(0, now_ns - newest)) * 1e-6;
  // The stream's first arrival is its own edge: counted stamps come strictly after `since`.
  const TimeNs since = std::max(first_ns_, last_dropped_ns_);
  const std::vector<TimeNs> v(stamps_.begin(), stamps_.end());
  h.rate_hz = window_rate_hz(v, since, now_ns, window_ns_);
  return h;
}

}  // namespace twinsight::net
