// Per-robot, time-indexed history of broadcast headings, with an online estimate of each
// sender's clock offset. Owned by the pipeline thread (thread-compatible: no locking; the
// receiver hands samples over through its inbox, HeadingReceiver::drain()).
//
// Clock model (docs/nimbro.md): a sample stamped s_i on the sender's clock arrives at local
// time r_i = s_i + offset + latency_i, latency_i >= L_min >= 0. Over a sliding window of
// offset_window_ms (by receive time) the store keeps D = min_i (r_i - s_i) = offset + L_min
// (exact once one packet of the window had minimal latency; a monotonic deque makes it O(1)
// amortised). The offset estimate is D - assumed_min_latency_ms, and local time t maps to
// sender time t - offset. A delay r - s more than clock_jump_ms away from D for
// clock_jump_samples samples in a row (or once, when it is below D) means the sender's clock
// jumped: that robot's history and window restart.
#pragma once
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/net/clock_offset.hpp"

namespace twinsight::net {

enum class Extrapolation : std::uint8_t {
  kHold,    ///< Beyond the newest sample: its heading (zero-order hold).
  kLinear,  ///< Beyond the newest sample: its heading + rate of the last two samples * dt.
};

struct HeadingStoreConfig {
  int history_samples = 300;             ///< Per robot (10 s at 30 Hz).
  double stale_after_ms = 500.0;         ///< is_stale() when nothing arrived for this long.
  double max_gap_ms = 250.0;             ///< Interpolate only between samples this close.
  double max_extrapolation_ms = 100.0;   ///< Beyond the data by at most this much.
  Extrapolation extrapolation = Extrapolation::kHold;
  double offset_window_ms = 10000.0;     ///< Sliding window of the min-delay estimate.
  double assumed_min_latency_ms = 0.0;   ///< L_min subtracted from D.
  double clock_jump_ms = 1000.0;         ///< |delay - D| beyond this = sender clock jump.
  int clock_jump_samples = 3;            ///< Consecutive late samples before a restart.
};

/// Keys: history_samples, stale_after_ms, max_gap_ms, max_extrapolation_ms,
/// extrapolation (hold|linear), offset_window_ms, assumed_min_latency_ms, clock_jump_ms,
/// clock_jump_samples. Calls m.finish().
HeadingStoreConfig parse_heading_store_config(const config::Map& m);
/// The `heading_store:` section's keys (also `observer.store`).
const config::Section<HeadingStoreConfig>& heading_store_config_schema();

enum class AddResult : std::uint8_t {
  kOk,
  kNonFinite,     ///< NaN or inf heading: rejected.
  kOutOfRange,    ///< |heading| > 2 pi: rejected.
  kDuplicate,     ///< Same sender stamp as a stored sample: ignored.
  kClockSuspect,  ///< Delay far above the estimate: held back (see clock_jump_samples).
  kClockReset,    ///< Accepted after restarting this robot's history and clock estimate.
};

struct HeadingStoreCounters {
  std::uint64_t added = 0;  ///< kOk + kClockReset.
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t rejected_out_of_range = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;  ///< Accepted, but older than the newest sample.
  std::uint64_t clock_suspect = 0;
  std::uint64_t clock_resets = 0;
};

class HeadingStore {
 public:
  /// Throws std::invalid_argument on a config value out of range (start-up).
  explicit HeadingStore(HeadingStoreConfig cfg = {});

  /// Adds a sample. recv_ns: local (CLOCK_MONOTONIC) receive time, non-decreasing per robot;
  /// sender_stamp_ns: the message stamp on the sender's clock; heading_rad in [-2pi, 2pi]
  /// (stored wrapped to (-pi, pi]).
  AddResult add(int robot_id, TimeNs recv_ns, TimeNs sender_stamp_ns, double heading_rad);

  /// Heading at local time t_local, wrapped to (-pi, pi]: circular interpolation between the
  /// two samples around the mapped sender time, bounded extrapolation beyond the data; nullopt
  /// for an unknown robot, a gap wider than max_gap_ms, or beyond max_extrapolation_ms.
  [[nodiscard]] std::optional<double> heading_at(int robot_id, TimeNs t_local) const;

  /// True for an unknown robot or when its last sample arrived more than stale_after_ms before
  /// `now` (local clock).
  [[nodiscard]] bool is_stale(int robot_id, TimeNs now) const;

  /// Robots with at least one sample, ascending.
  [[nodiscard]] std::vector<int> robots() const;

  /// Estimated local - sender clock offset (D - assumed_min_latency), ns.
  [[nodiscard]] std::optional<TimeNs> offset_estimate_ns(int robot_id) const;
  /// Local receive time of the robot's newest arrival.
  [[nodiscard]] std::optional<TimeNs> last_recv_ns(int robot_id) const;
  /// Samples currently held for the robot.
  [[nodiscard]] std::size_t size(int robot_id) const;

  [[nodiscard]] const HeadingStoreCounters& counters() const { return counters_; }
  [[nodiscard]] const HeadingStoreConfig& config() const { return cfg_; }

 private:
  struct Sample {
    TimeNs stamp_ns;  ///< Sender clock.
    double heading_rad;
  };
  struct Robot {
    std::deque<Sample> history;  ///< Ascending stamp.
    ClockOffset clock;
    TimeNs last_recv_ns = 0;
  };

  HeadingStoreConfig cfg_;
  std::map<int, Robot> robots_;
  HeadingStoreCounters counters_;
};

}  // namespace twinsight::net
