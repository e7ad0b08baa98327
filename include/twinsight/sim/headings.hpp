// Heading broadcasts of the simulated robots: magnetometer heading (true
// heading + white noise + per-robot bias + position-dependent disturbance)
// sent at a fixed rate through a network model (latency with jitter,
// Gilbert-Elliott random/burst loss, Poisson and scripted multi-second
// outages, sender clock offset), optionally behind the NimbRo sender's rate
// limiter (network.sender_rate_limit_hz: a message it does not send is not
// returned at all). Deterministic by seed; thread-compatible, owned by the World.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/sim/rate_limiter.hpp"
#include "twinsight/sim/scenario.hpp"

namespace twinsight::sim {

/// One broadcast as sent (a row of headings.csv).
struct HeadingMessage {
  int robot_id = 0;
  TimeNs send_stamp_ns = 0;    ///< Sim (observer) clock.
  TimeNs recv_stamp_ns = 0;    ///< Sim clock; meaningless when lost.
  TimeNs sender_stamp_ns = 0;  ///< Sender's clock (send time + its offset): the message stamp.
  double heading_rad = 0.0;    ///< Measured heading, field frame, wrapped.
  bool lost = false;
};

enum class LinkState : std::uint8_t { kGood, kBurst, kOutage };

class HeadingChannel {
 public:
  HeadingChannel(int robot_id, const NetworkConfig& config, std::uint64_t seed, TimeNs start_ns);

  /// Messages whose send time lies in (t0, t1]; the robot's true heading and
  /// position are interpolated linearly between the two instants. Messages the
  /// rate limiter holds back are left out (counted by rate_limiter()); every
  /// random draw is made for them too, so the other messages are those the
  /// same channel without the limiter gives.
  void generate(TimeNs t0, TimeNs t1, double yaw0_rad, double yaw1_rad, double x0_m, double y0_m,
                double x1_m, double y1_m, std::vector<HeadingMessage>& out);

  [[nodiscard]] TimeNs clock_offset_ns() const { return offset_ns_; }
  /// True when a scripted outage (NetworkConfig::outages) covers this robot at `send_ns`.
  [[nodiscard]] bool in_scripted_outage(TimeNs send_ns) const;
  [[nodiscard]] double bias_rad() const { return bias_rad_; }
  /// The sender's rate limiter (off unless network.sender_rate_limit_hz > 0) and its counts.
  [[nodiscard]] const SenderRateLimiter& rate_limiter() const { return limiter_; }

 private:
  int id_;
  NetworkConfig c_;
  std::mt19937_64 rng_;
  TimeNs start_ns_;  ///< Scenario start (sim clock): scripted outages are relative to it.
  TimeNs next_send_ns_;
  TimeNs offset_ns_;
  double bias_rad_;
  double dist_phase_x_, dist_phase_y_;
  LinkState state_ = LinkState::kGood;
  TimeNs outage_end_ns_ = 0;
  TimeNs next_outage_ns_;
  SenderRateLimiter limiter_;
};

}  // namespace twinsight::sim
