// The periodic one-line status (log and systemd STATUS=). Plain data and a
// pure formatter; the counters are atomics shared by their writer thread and
// the Asio thread that reads them (thread-safe).
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace twinsight::daemon {

/// Network packet counters. Written by the network code on the Asio thread
/// (heading receiver: in/bad; pose sender: out) once the lead wires it.
struct PacketCounters {
  std::atomic<std::uint64_t> in{0};
  std::atomic<std::uint64_t> out{0};
  std::atomic<std::uint64_t> bad{0};
};

/// One status period's figures.
struct StatusSample {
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
  std::uint64_t packets_in = 0, packets_out = 0, packets_bad = 0;  ///< In the period.
  std::uint64_t config_generation = 1;
  /// Capture-to-output latency: from the capture thread getting the frame to its pose packet
  /// being handed to the socket (the pipeline's end when pose output is off), ms.
  struct Latency {
    std::uint64_t count = 0;  ///< Frames measured.
    double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
  };
  Latency latency;        ///< In the period.
  Latency latency_total;  ///< Since start.
  // Faults survived, since start (issue 7).
  std::uint64_t source_reopens_total = 0;   ///< Successful reopens of a failed source.
  std::uint64_t unknown_senders_total = 0;  ///< Heading datagrams from unconfigured senders.
  std::uint64_t send_errors_total = 0;      ///< Pose datagrams the socket refused.
};

/// "status: src=... state=streaming fps_in=30.0 fps_out=30.0 drops=0 (total 0) src_gaps=0 ...
///  latency_ms[p50=.. p99=.. max=.. n=..] latency_total_ms[p50=.. p99=.. max=.. n=..]
///  faults[reopens=.. unknown_sender=.. send_errors=..]"
std::string format_status(const StatusSample& s);
/// Shorter text for sd_notify STATUS=.
std::string format_systemd_status(const StatusSample& s);

}  // namespace twinsight::daemon
