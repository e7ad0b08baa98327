#include "twinsight/net/clock_offset.hpp"

namespace twinsight::net {

ClockCheck ClockOffset::observe(TimeNs recv_ns, TimeNs delay_ns) {
  ClockCheck result = ClockCheck::kOk;
  if (!min_q_.empty()) {
    const TimeNs d_min = min_q_.front().delay_ns;
    const bool below = delay_ns < d_min - jump_ns_;
    const bool above = delay_ns > d_min + jump_ns_;
    if (above && ++suspect_run_ < jump_samples_) return ClockCheck::kSuspect;
    if (below || above) {
      min_q_.clear();
      result = ClockCheck::kJumped;
    }
    suspect_run_ = 0;
  }
  while (!min_q_.empty() && min_q_.back().delay_ns >= delay_ns) min_q_.pop_back();
  min_q_.push_back({recv_ns, delay_ns});
  while (min_q_.size() > 1 && recv_ns - min_q_.front().recv_ns > window_ns_) min_q_.pop_front();
  return result;
}

std::optional<TimeNs> ClockOffset::offset_ns() const {
  if (min_q_.empty()) return std::nullopt;
  return min_q_.front().delay_ns - min_latency_ns_;
}

void ClockOffset::clear() {
  min_q_.clear();
  suspect_run_ = 0;
}

}  // namespace twinsight::net
