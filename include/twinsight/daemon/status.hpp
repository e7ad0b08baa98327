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
  std::uint64_t source_failures_total = 0;  ///< Read + open failures since start.
  std::vector<std::pair<std::string, double>> stage_ms;  ///< Mean ms per frame, per stage.
  double total_ms = 0.0;            ///< Mean pipeline ms per frame (all stages + output).
  std::uint64_t packets_in = 0, packets_out = 0, packets_bad = 0;  ///< In the period.
  std::uint64_t config_generation = 1;
};

/// "status: src=... state=streaming fps_in=30.0 fps_out=30.0 drops=0 (total 0) ..."
std::string format_status(const StatusSample& s);
/// Shorter text for sd_notify STATUS=.
std::string format_systemd_status(const StatusSample& s);

}  // namespace twinsight::daemon
