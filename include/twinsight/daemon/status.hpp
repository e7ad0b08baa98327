// The periodic one-line status (log, systemd STATUS=, the live view's /status.json) and the
// final one at stop. Plain data and pure formatters (thread-compatible); the daemon fills a
// StatusSample on its Asio thread.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "twinsight/daemon/robot_board.hpp"
#include "twinsight/net/observer_state.hpp"
#include "twinsight/net/stream_rate.hpp"

namespace twinsight::daemon {

enum class StatusKind : std::uint8_t {
  kPeriodic,  ///< One status period: "status: ...".
  kFinal,     ///< The whole run, at stop: "final status (S s): ...".
};

/// The observer's own inputs since start (observer.mode state), for the status line.
struct ObserverStatus {
  enum class Mode : std::uint8_t { kStatic, kState };
  Mode mode = Mode::kStatic;  ///< kStatic: a fixed camera, nothing below is used.
  std::uint64_t frames = 0;   ///< Frames that sampled the observer's state.
  /// Per net::ObserverInput: status at the latest frame, frames it was stale / missing
  /// (the frames that fell back: static camera, nominal trunk, configured heading, egocentric
  /// only), samples stored.
  std::array<net::InputStatus, net::kObserverInputs> last{
      net::InputStatus::kMissing, net::InputStatus::kMissing, net::InputStatus::kMissing,
      net::InputStatus::kMissing};
  std::array<std::uint64_t, net::kObserverInputs> stale_frames{}, missing_frames{}, samples{};
  std::uint64_t datagrams = 0;       ///< Observer-state datagrams received.
  std::uint64_t bad = 0;             ///< ... malformed or rejected (receiver's bad_total()).
  std::uint64_t unknown_sender = 0;  ///< ... from senders not in observer.senders.
};

/// One status period's figures (or the whole run's, kFinal).
struct StatusSample {
  StatusKind kind = StatusKind::kPeriodic;
  std::string source;               ///< FrameSource::describe().
  std::string capture_state;        ///< io::to_string(CaptureState).
  double period_s = 0.0;            ///< Length of the period measured.
  std::uint64_t frames_in = 0;      ///< Captured in the period.
  std::uint64_t frames_out = 0;     ///< Processed in the period.
  std::uint64_t drops = 0;          ///< Queue drops in the period.
  std::uint64_t drops_total = 0;
  /// Frames the source skipped before the daemon saw them (Frame::seq gaps), since start.
  std::uint64_t src_gaps_total = 0;
  std::uint64_t source_failures_total = 0;  ///< Read + open failures since start.
  std::vector<std::pair<std::string, double>> stage_ms;  ///< Mean ms per frame, per stage.
  double total_ms = 0.0;            ///< Mean pipeline ms per frame (all stages + output).
  // Datagrams in the period. in: heading and observer-state datagrams received (every
  // sender); out: pose datagrams queued; bad: heading datagrams from configured senders that
  // were malformed (header, topic, type, fragment, size, payload, RobotHeading) or found the
  // inbox full, observer-state datagrams that were malformed or rejected, plus pose datagrams
  // the socket refused; unknown: datagrams of either input from unconfigured senders.
  std::uint64_t packets_in = 0, packets_out = 0, packets_bad = 0, packets_unknown = 0;
  std::uint64_t config_generation = 1;
  /// Capture-to-output latency: from the capture thread getting the frame to its pose packet
  /// being handed to the socket (the pipeline's end when pose output is off), ms.
  struct Latency {
    std::uint64_t count = 0;  ///< Frames measured.
    double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
  };
  Latency latency;        ///< In the period.
  Latency latency_total;  ///< Since start.
  // Faults survived, since start (docs/reliability.md).
  std::uint64_t source_reopens_total = 0;   ///< Successful reopens of a failed source.
  std::uint64_t unknown_senders_total = 0;  ///< Heading datagrams from unconfigured senders.
  std::uint64_t send_errors_total = 0;      ///< Pose datagrams the socket refused.
  /// Each configured robot's heading stream at the end of the period (rate over
  /// heading_receiver.rate_window_ms, stale after heading_store.stale_after_ms).
  std::vector<net::HeadingStream> heading_streams;
  /// What the camera last made of each robot the identifier reported (RobotBoard), ages at
  /// the end of the period.
  std::vector<RobotSeen> robots;
  ObserverStatus observer;  ///< Since start.
};

/// "status: src=... state=streaming fps_in=30.0 fps_out=30.0 drops=0 (total 0) src_gaps=0 ...
///  packets in/out/bad/unknown=../../../.. cfg=..
///  latency_ms[p50=.. p99=.. max=.. n=..] latency_total_ms[p50=.. p99=.. max=.. n=..]
///  faults[reopens=.. unknown_sender=.. send_errors=..]
///  headings[1=30.0Hz,12ms 2=0.0Hz,2400ms 3=never] stale=[2 3(never)]"
/// (headings[] and stale= only when robots are configured; stale=none when all are fresh).
std::string format_status(const StatusSample& s);
/// " headings[...] stale=[...]" of format_status (empty without streams).
std::string format_heading_streams(const std::vector<net::HeadingStream>& streams);
/// " observer[heading=fresh head_joints=stale trunk=missing field_pose=missing
///  stale_frames=0/12/0/0 missing_frames=0/0/40/40 frames=52 datagrams=30 bad=2 unknown=0]"
/// (empty for a fixed camera). The frames counted stale or missing are the frames that fell
/// back: the static camera (head_joints), the nominal trunk, the configured heading, no field
/// frame (field_pose).
std::string format_observer_status(const ObserverStatus& o);
/// Shorter text for sd_notify STATUS=.
std::string format_systemd_status(const StatusSample& s);
/// The sample as one JSON object on one line, written with nlohmann::ordered_json (keys in the
/// order listed; the live view's /status.json "daemon" member): fps, drops,
/// packets, each robot's heading stream {robot_id, state, rate_hz, age_ms, headings}, each
/// robot the camera reported {robot_id, state (ident::to_string), seen_age_ms (null: never),
/// x_m, y_m} as "robots", and
/// "observer": {"mode", per input {"status", "stale_frames", "missing_frames", "samples"},
/// "frames", "datagrams", "bad", "unknown_sender"}. Figures keep their precision: period_s 3
/// decimals, fps and rate_hz 2, ages 1, positions 3 (printed as the shortest text of that
/// value: 30.0, not 30.00).
std::string format_status_json(const StatusSample& s);

}  // namespace twinsight::daemon
