#include "twinsight/sim/headings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "twinsight/core/angle.hpp"

namespace twinsight::sim {
namespace {

TimeNs next_outage(std::mt19937_64& rng, const NetworkConfig& c, TimeNs after) {
  if (c.outage_rate_per_min <= 0.0) return std::numeric_limits<TimeNs>::max();
  std::exponential_distribution<double> e(c.outage_rate_per_min / 60.0);
  return after + from_seconds(e(rng));
}

}  // namespace

HeadingChannel::HeadingChannel(int robot_id, const NetworkConfig& config, std::uint64_t seed,
                               TimeNs start_ns)
    : id_(robot_id),
      c_(config),
      rng_(seed),
      start_ns_(start_ns),
      limiter_(config.sender_rate_limit_hz) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  next_send_ns_ = start_ns + from_seconds(u(rng_) / c_.rate_hz);
  offset_ns_ = from_seconds((u(rng_) * 2.0 - 1.0) * c_.clock_offset_max_ms * 1e-3);
  bias_rad_ = deg_to_rad((u(rng_) * 2.0 - 1.0) * c_.heading_bias_max_deg);
  dist_phase_x_ = u(rng_) * kTwoPi;
  dist_phase_y_ = u(rng_) * kTwoPi;
  next_outage_ns_ = next_outage(rng_, c_, start_ns);
}

bool HeadingChannel::in_scripted_outage(TimeNs send_ns) const {
  const double t_s = to_seconds(send_ns - start_ns_);
  for (const ScriptedOutage& o : c_.outages) {
    const bool mine = o.robot_ids.empty() ||
                      std::find(o.robot_ids.begin(), o.robot_ids.end(), id_) != o.robot_ids.end();
    if (mine && t_s >= o.start_s && t_s < o.start_s + o.duration_s) return true;
  }
  return false;
}

void HeadingChannel::generate(TimeNs t0, TimeNs t1, double yaw0, double yaw1, double x0, double y0,
                              double x1, double y1, std::vector<HeadingMessage>& out) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const TimeNs period = from_seconds(1.0 / c_.rate_hz);
  while (next_send_ns_ <= t1) {
    const TimeNs ts = next_send_ns_;
    // A small send-time jitter of the robot's own loop (+-1 ms).
    next_send_ns_ += period + from_seconds((u(rng_) - 0.5) * 2e-3);
    if (ts <= t0) continue;
    const double a = t1 > t0 ? static_cast<double>(ts - t0) / static_cast<double>(t1 - t0) : 1.0;
    const double yaw = yaw0 + wrap_angle(yaw1 - yaw0) * a;
    const double x = x0 + (x1 - x0) * a, y = y0 + (y1 - y0) * a;
    const double s = c_.disturbance_scale_m;
    const double disturbance = deg_to_rad(c_.disturbance_deg) * std::sin(x / s + dist_phase_x_) *
                               std::cos(y / s + dist_phase_y_);
    HeadingMessage m;
    m.robot_id = id_;
    m.send_stamp_ns = ts;
    m.sender_stamp_ns = ts + offset_ns_;
    m.heading_rad =
        wrap_angle(yaw + bias_rad_ + disturbance + deg_to_rad(c_.heading_noise_deg) * n(rng_));
    // Latency: base + half-normal jitter (a long tail towards late packets), or uniform
    // +-jitter around the base.
    const double lat_ms =
        c_.jitter_distribution == JitterDistribution::kUniform
            ? std::max(0.0, c_.latency_ms + (u(rng_) * 2.0 - 1.0) * c_.jitter_ms)
            : c_.latency_ms + std::abs(n(rng_)) * c_.jitter_ms;
    m.recv_stamp_ns = ts + from_seconds(lat_ms * 1e-3);
    // Link state.
    if (ts >= next_outage_ns_) {
      std::uniform_real_distribution<double> d(c_.outage_min_s, c_.outage_max_s);
      outage_end_ns_ = ts + from_seconds(d(rng_));
      next_outage_ns_ = next_outage(rng_, c_, outage_end_ns_);
      state_ = LinkState::kOutage;
    }
    if (state_ == LinkState::kOutage && ts >= outage_end_ns_) state_ = LinkState::kGood;
    if (state_ == LinkState::kGood && u(rng_) < c_.burst_enter_prob)
      state_ = LinkState::kBurst;
    else if (state_ == LinkState::kBurst && u(rng_) < c_.burst_exit_prob)
      state_ = LinkState::kGood;
    const double p = state_ == LinkState::kOutage  ? 1.0
                     : state_ == LinkState::kBurst ? c_.burst_loss_prob
                                                   : c_.loss_prob;
    m.lost = u(rng_) < p;
    if (in_scripted_outage(ts)) m.lost = true;  // after the draw: the RNG stream is unchanged
    // The sender's limiter acts before the wire (a lost message was still sent), after
    // every draw (the random stream is the same with and without it).
    if (limiter_.enabled() && limiter_.offer(ts) == RateVerdict::kDrop) continue;
    out.push_back(m);
  }
}

}  // namespace twinsight::sim
