// The NimbRo udp_sender's per-topic rate limiter (a topic's `rate: R` in its launch file): a
// message that reaches the sender sooner than 1/R after the last message it *sent* is not sent.
// Pure rule plus a one-topic state; thread-compatible (owned by the HeadingChannel's thread).
#pragma once
#include <cstdint>

#include "twinsight/core/time.hpp"

namespace twinsight::sim {

enum class RateVerdict : std::uint8_t {
  kSend,  ///< At least 1/R after the last sent message (or the first one): sent.
  kDrop,  ///< Sooner than 1/R after the last sent message: never sent.
};

/// The rule alone: kDrop when a message was sent before (has_sent) and
/// now_ns - last_sent_ns < min_interval_ns; else kSend.
RateVerdict rate_limit_verdict(bool has_sent, TimeNs last_sent_ns, TimeNs now_ns,
                               TimeNs min_interval_ns);

/// One topic's limiter. rate_hz <= 0: off (every message is sent).
class SenderRateLimiter {
 public:
  explicit SenderRateLimiter(double rate_hz);
  /// The verdict for a message reaching the sender at now_ns (sender's send times do not
  /// decrease); a sent message becomes the last sent one.
  RateVerdict offer(TimeNs now_ns);
  [[nodiscard]] bool enabled() const { return min_interval_ns_ > 0; }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }

 private:
  TimeNs min_interval_ns_ = 0;  ///< 1/R in ns; 0 = off.
  bool has_sent_ = false;
  TimeNs last_sent_ns_ = 0;
  std::uint64_t sent_ = 0, dropped_ = 0;
};

}  // namespace twinsight::sim
