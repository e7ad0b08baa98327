// Sender-clock offset of one stream, as the heading and observer stores use it: a sample
// stamped s on the sender's clock arrives at local time r = s + offset + latency; the
// estimate keeps the sliding-window minimum D of r - s over `window_ns` of arrivals and
// gives offset = D - assumed_min_latency. A delay `jump_ns` below D, or `jump_samples`
// times in a row above it, means the sender's clock jumped: the window restarts and the
// caller drops the stream's history. Pure; thread-compatible (the stores lock around it).
#pragma once
#include <cstdint>
#include <deque>
#include <optional>

#include "twinsight/core/time.hpp"

namespace twinsight::net {

enum class ClockCheck : std::uint8_t {
  kOk,       ///< Taken into the window.
  kSuspect,  ///< Far above the window minimum, not yet jump_samples times: not taken.
  kJumped,   ///< The sender's clock jumped: the window restarted with this delay.
};

class ClockOffset {
 public:
  ClockOffset() = default;  ///< Zero window and jump: configure with the other constructor.
  ClockOffset(TimeNs window_ns, TimeNs jump_ns, int jump_samples, TimeNs assumed_min_latency_ns)
      : window_ns_(window_ns), jump_ns_(jump_ns), jump_samples_(jump_samples),
        min_latency_ns_(assumed_min_latency_ns) {}

  /// One arrival at local `recv_ns` with delay recv - sender stamp.
  ClockCheck observe(TimeNs recv_ns, TimeNs delay_ns);
  /// Local time minus sender time (D - assumed_min_latency); nullopt before any arrival.
  [[nodiscard]] std::optional<TimeNs> offset_ns() const;
  [[nodiscard]] bool empty() const { return min_q_.empty(); }
  void clear();

 private:
  struct DelaySample {
    TimeNs recv_ns;
    TimeNs delay_ns;
  };
  TimeNs window_ns_ = 0, jump_ns_ = 0;
  int jump_samples_ = 1;
  TimeNs min_latency_ns_ = 0;
  std::deque<DelaySample> min_q_;  ///< Monotonic: ascending delay, ascending recv.
  int suspect_run_ = 0;
};

}  // namespace twinsight::net
