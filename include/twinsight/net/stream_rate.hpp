// Per-robot heading stream figures for the operator: arrival rate over a recent window, age of
// the newest heading, fresh / stale. window_rate_hz() and stream_state() are pure functions of
// the arrival stamps; StreamWindow keeps one stream's recent stamps (thread-compatible: the
// heading receiver guards each with its mutex); HeadingStream is the plain-data snapshot.
#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>

#include "twinsight/core/time.hpp"

namespace twinsight::net {

/// Arrival rate over the window ending at now_ns, Hz: the stamps s with from < s <= now_ns,
/// divided by (now_ns - from), where from = max(now_ns - window_ns, since_ns). since_ns is the
/// first stamp the stream ever had, or the newest stamp let go of (what lies before it is not
/// known), so a stream younger than the window reads its true rate instead of a ramp. 0 when
/// now_ns <= from. `stamps` ascending.
double window_rate_hz(std::span<const TimeNs> stamps, TimeNs since_ns, TimeNs now_ns,
                      TimeNs window_ns);

enum class StreamState : std::uint8_t {
  kNeverHeard,  ///< No heading from this robot since start.
  kFresh,       ///< The newest heading is at most stale_after_ms old.
  kStale,       ///< The newest heading is older than stale_after_ms.
};
const char* to_string(StreamState s);

/// kNeverHeard when newest_ns == 0; else kStale when now_ns - newest_ns > stale_after_ms.
StreamState stream_state(TimeNs newest_ns, TimeNs now_ns, double stale_after_ms);

/// One robot's heading stream at one instant (plain data).
struct HeadingStream {
  int robot_id = 0;
  StreamState state = StreamState::kNeverHeard;
  double rate_hz = 0.0;        ///< window_rate_hz over the receiver's rate_window_ms.
  double age_ms = 0.0;         ///< now - arrival of the newest heading; 0 when never heard.
  std::uint64_t headings = 0;  ///< Headings received since start.
};

/// The recent arrival stamps of one stream, at most max_stamps (the oldest are let go first,
/// and window_rate_hz() is told so). Thread-compatible.
class StreamWindow {
 public:
  StreamWindow(TimeNs window_ns, std::size_t max_stamps);
  /// Records an arrival; stamps must not decrease (an earlier one is taken as equal to the newest).
  void add(TimeNs recv_ns);
  /// The figures at now_ns (state from stale_after_ms).
  [[nodiscard]] HeadingStream at(int robot_id, TimeNs now_ns, double stale_after_ms) const;
  /// Arrival of the newest heading; 0 when none.
  [[nodiscard]] TimeNs newest_ns() const { return stamps_.empty() ? 0 : stamps_.back(); }

 private:
  TimeNs window_ns_;
  std::size_t max_stamps_;
  std::deque<TimeNs> stamps_;
  TimeNs first_ns_ = 0;         ///< First arrival ever (0: none).
  TimeNs last_dropped_ns_ = 0;  ///< Newest stamp let go of (0: none).
  std::uint64_t total_ = 0;
};

}  // namespace twinsight::net
