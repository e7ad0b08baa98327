// The observer's own state, time-indexed: its heading (its own RobotHeading stream), its head
// joints (pan, tilt), its trunk angles (pitch, roll) and its field pose from localization.
//
// Threads: thread-safe. The network thread adds samples (ObserverReceiver, and the heading
// receiver's tap for the observer's own robot id); the pipeline thread calls sample_at() once
// per frame; any thread may read counters(). One mutex guards everything; each call holds it
// for O(log history) work.
//
// Each input is one channel with the tolerance of the teammates' heading streams
// (net::HeadingStore, same HeadingStoreConfig keys): a sample stamped s on the sender's clock
// arrives at local time r = s + offset + latency; the channel keeps the sliding-window minimum
// D of r - s (offset_window_ms) and maps local t to sender time t - (D - assumed_min_latency);
// a delay clock_jump_ms away from D (clock_jump_samples times in a row when above it, once when
// below) restarts the channel (sender clock jump). Between samples at most max_gap_ms apart
// values are interpolated (angles circularly, wrapped to (-pi, pi]); beyond the data they are
// held (or extrapolated linearly) for at most max_extrapolation_ms.
//
// sample_at(t) gives each input an explicit InputStatus:
//   kFresh   a value at t as above, and the newest sample arrived at most stale_after_ms
//            before t;
//   kStale   samples exist but none covers t (gap, too far beyond the data, or the newest
//            arrived too long before t);
//   kMissing no sample since start (or since a clock restart emptied the channel).
// Values are meaningful only with kFresh; the caller decides the fallback and flags it. Every
// sample_at() counts each input's status (frames_fresh/stale/missing), so a stale or missing
// input never goes unnoticed.
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <mutex>

#include "twinsight/core/time.hpp"
#include "twinsight/net/clock_offset.hpp"
#include "twinsight/net/heading_store.hpp"

namespace twinsight::net {

enum class ObserverInput : std::uint8_t { kHeading, kHeadJoints, kTrunk, kFieldPose, kCount };
inline constexpr std::size_t kObserverInputs = static_cast<std::size_t>(ObserverInput::kCount);
const char* to_string(ObserverInput i);

enum class InputStatus : std::uint8_t { kFresh, kStale, kMissing };
const char* to_string(InputStatus s);

/// One sample's values, by input (unused members stay 0). Radians, metres.
struct ObserverValues {
  double heading_rad = 0.0;                       ///< kHeading: absolute yaw, field frame.
  double pan_rad = 0.0, tilt_rad = 0.0;           ///< kHeadJoints.
  double trunk_pitch_rad = 0.0, trunk_roll_rad = 0.0;  ///< kTrunk.
  double field_x_m = 0.0, field_y_m = 0.0, field_theta_rad = 0.0;  ///< kFieldPose.
  bool has_field_cov = false;
  std::array<double, 6> field_cov{};  ///< xx, xy, xtheta, yy, ytheta, thetatheta (held, not
                                      ///< interpolated: the older sample's).
};

/// The observer's state at one local instant. Plain data.
struct ObserverSample {
  TimeNs t_local_ns = 0;
  std::array<InputStatus, kObserverInputs> status{InputStatus::kMissing, InputStatus::kMissing,
                                                  InputStatus::kMissing, InputStatus::kMissing};
  ObserverValues values;  ///< Valid per input only where status is kFresh.
  [[nodiscard]] InputStatus of(ObserverInput i) const {
    return status[static_cast<std::size_t>(i)];
  }
};

/// How add() took a sample.
enum class ObserverAddResult : std::uint8_t {
  kOk,
  kNonFinite,     ///< A NaN or inf value: rejected.
  kOutOfRange,    ///< An angle beyond +-2 pi or a coordinate beyond +-100 m: rejected.
  kDuplicate,     ///< Same sender stamp as a stored sample: ignored.
  kClockSuspect,  ///< Delay far above the estimate: held back (clock_jump_samples).
  kClockReset,    ///< Accepted after restarting the channel (sender clock jumped).
};
const char* to_string(ObserverAddResult r);

struct ObserverInputCounters {
  std::uint64_t added = 0;  ///< kOk + kClockReset.
  std::uint64_t rejected = 0;  ///< kNonFinite + kOutOfRange.
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t clock_suspect = 0;
  std::uint64_t clock_resets = 0;
  std::uint64_t frames_fresh = 0;    ///< sample_at() calls that found it fresh ...
  std::uint64_t frames_stale = 0;    ///< ... stale ...
  std::uint64_t frames_missing = 0;  ///< ... missing.
  InputStatus last_status = InputStatus::kMissing;  ///< Of the latest sample_at().
  TimeNs last_recv_ns = 0;                          ///< Newest arrival; 0 = none.
};

struct ObserverStoreCounters {
  std::array<ObserverInputCounters, kObserverInputs> inputs{};
  std::uint64_t samples = 0;  ///< sample_at() calls.
  [[nodiscard]] const ObserverInputCounters& of(ObserverInput i) const {
    return inputs[static_cast<std::size_t>(i)];
  }
};

class ObserverStore {
 public:
  /// Same keys and ranges as heading_store (parse_heading_store_config). Throws
  /// std::invalid_argument on a value out of range (start-up).
  explicit ObserverStore(HeadingStoreConfig cfg = {});

  /// Adds one sample of `input` (only that input's members of `v` are read). recv_ns: local
  /// CLOCK_MONOTONIC arrival; sender_stamp_ns: the message stamp on the sender's clock.
  ObserverAddResult add(ObserverInput input, TimeNs recv_ns, TimeNs sender_stamp_ns,
                        const ObserverValues& v);

  /// Every input at local time t (see the header comment); counts each input's status.
  ObserverSample sample_at(TimeNs t_local_ns);

  [[nodiscard]] ObserverStoreCounters counters() const;
  [[nodiscard]] const HeadingStoreConfig& config() const { return cfg_; }

 private:
  static constexpr std::size_t kDims = 3;
  struct Sample {
    TimeNs stamp_ns;
    std::array<double, kDims> v;
    bool has_cov;
    std::array<double, 6> cov;
  };
  struct Channel {
    std::deque<Sample> history;  ///< Ascending sender stamp.
    ClockOffset clock;
  };

  [[nodiscard]] InputStatus value_at(ObserverInput input, TimeNs t_local, Sample& out) const;

  HeadingStoreConfig cfg_;
  mutable std::mutex mutex_;
  std::array<Channel, kObserverInputs> channels_;
  ObserverStoreCounters counters_;
};

}  // namespace twinsight::net
