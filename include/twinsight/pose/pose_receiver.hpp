// Multicast UDP receiver of fused-pose packets (boost::asio): joins the group on one interface,
// checks framing, MAC (team key) and the replay window per (team, observer), counts rejects by
// DecodeResult and hands accepted packets to a callback. Used by `twinsight listen` and tests.
//
// Threading: owned by the network thread (the thread running the io_context): call open(),
// close() and the destructor there, or while the io_context is not running. The callback runs
// on the network thread. counters() is thread-safe.
#pragma once
#include <array>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "twinsight/core/status.hpp"
#include "twinsight/pose/key.hpp"
#include "twinsight/pose/pose_packet.hpp"

namespace twinsight::pose {

struct PoseReceiverConfig {
  std::string group = "239.255.43.21";  ///< IPv4 multicast group.
  int port = 17010;
  /// Interface to join the group on, by IPv4 address; "" = chosen by the system.
  std::string interface_address = "127.0.0.1";
};

/// Snapshot; by_result[static_cast<size_t>(DecodeResult::kOk)] counts accepted packets.
struct PoseReceiverCounters {
  std::uint64_t datagrams = 0;       ///< Everything read from the socket.
  std::uint64_t receive_errors = 0;  ///< Socket errors (the receiver keeps going).
  std::array<std::uint64_t, kDecodeResultCount> by_result{};
  [[nodiscard]] std::uint64_t accepted() const { return by_result[0]; }
  [[nodiscard]] std::uint64_t rejected() const { return datagrams - accepted(); }
  [[nodiscard]] std::uint64_t count(DecodeResult r) const {
    return by_result[static_cast<std::size_t>(r)];
  }
};

/// "accepted=3 rejected=2 (bad_mac=1 replayed=1)"; lists only non-zero reasons.
std::string format_counters(const PoseReceiverCounters& c);

class PoseReceiver {
 public:
  /// Called for each accepted packet with the sender's address ("a.b.c.d:port").
  using Handler = std::function<void(const PosePacket&, const std::string& from)>;

  PoseReceiver(boost::asio::io_context& io, PoseReceiverConfig config, TeamKey key,
               Handler on_packet);
  ~PoseReceiver();
  PoseReceiver(const PoseReceiver&) = delete;
  PoseReceiver& operator=(const PoseReceiver&) = delete;

  /// Opens the socket (SO_REUSEADDR), binds group:port, joins the group on the interface and
  /// starts receiving. Errors name the setting and the system's reason.
  Status open();
  /// Stops receiving; no callback runs after close() returns. Network thread.
  void close();

  [[nodiscard]] PoseReceiverCounters counters() const;  ///< Thread-safe.

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace twinsight::pose
