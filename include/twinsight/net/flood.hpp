// A heading flood (docs/reliability.md): sends NimbRo RobotHeading datagrams at a fixed rate over UDP, as
// a misbehaving robot or an attacker would, for reliability tests and `twinsight flood`. Each
// message is one uncompressed datagram with its own msg_id and topic counter, so a receiver
// that accepts the sender runs its whole path (parse, reassembly, inbox) on every one.
// Blocking: runs on the calling thread; thread-compatible.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>

#include "twinsight/core/status.hpp"

namespace twinsight::net {

struct FloodOptions {
  std::string to_address = "127.0.0.1";
  int to_port = 17001;                     ///< The daemon's heading_receiver.port.
  std::string from_address = "127.0.0.1";  ///< Local address to send from.
  /// Local port; 0 = ephemeral (an unknown sender unless the receiver lists the address with
  /// port 0). A configured robot's port makes the flood come from that robot.
  int from_port = 0;
  double rate_hz = 10000.0;    ///< Datagrams per second, paced in 1 ms steps.
  double duration_s = 10.0;    ///< Stop after this long ...
  std::uint64_t count = 0;     ///< ... or after this many datagrams (0 = no limit).
  double heading_rad = 1.0;    ///< The heading every message claims.
  double stamp_offset_s = 0.0; ///< Sender clock = CLOCK_MONOTONIC + this.
};

struct FloodResult {
  Status status;               ///< Not ok: could not bind or resolve (message names it).
  std::uint64_t sent = 0;      ///< Datagrams the socket accepted.
  std::uint64_t errors = 0;    ///< Sends the socket refused (e.g. ENOBUFS).
  double elapsed_s = 0.0;
};

/// Sends until duration_s, count or *stop (may be null; checked every 1 ms step).
FloodResult run_flood(const FloodOptions& options, const std::atomic<bool>* stop = nullptr);

}  // namespace twinsight::net
