#include "twinsight/sim/rate_limiter.hpp"

namespace twinsight::sim {

RateVerdict rate_limit_verdict(bool has_sent, TimeNs last_sent_ns, TimeNs now_ns,
                               TimeNs min_interval_ns) {
  if (has_sent && now_ns - last_sent_ns < min_interval_ns) return RateVerdict::kDrop;
  return RateVerdict::kSend;
}

SenderRateLimiter::SenderRateLimiter(double rate_hz)
    : min_interval_ns_(rate_hz > 0.0 ? from_seconds(1.0 / rate_hz) : 0) {}

RateVerdict SenderRateLimiter::offer(TimeNs now_ns) {
  const RateVerdict v = rate_limit_verdict(has_sent_, last_sent_ns_, now_ns, min_interval_ns_);
  if (v == RateVerdict::kDrop) {
    ++dropped_;
    return v;
  }
  has_sent_ = true;
  last_sent_ns_ = now_ns;
  ++sent_;
  return v;
}

}  // namespace twinsight::sim
