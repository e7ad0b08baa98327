// Multicast UDP sender of fused-pose packets (boost::asio).
//
// Threading: send() and counters() are thread-safe (the pipeline thread calls send()); the
// packet is numbered, encoded and signed in the caller's thread and the datagram is posted to
// the io_context, whose thread (the network thread) owns the socket. open() runs once, before
// the first send(), on the network thread or before the io_context runs. The sender may be
// destroyed while datagrams are in flight: they keep the socket alive until they complete.
// The io_context must outlive the sender and its posted work.
#pragma once
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/status.hpp"
#include "twinsight/pose/key.hpp"
#include "twinsight/pose/pose_packet.hpp"

namespace twinsight::pose {

/// Config section `pose_output:` of the daemon's YAML.
struct PoseOutputConfig {
  bool enabled = false;
  std::string group = "239.255.43.21";  ///< IPv4 multicast group (administratively scoped).
  int port = 17010;                     ///< UDP destination port.
  int ttl = 1;                          ///< Multicast TTL (hops); 1 = local subnet only.
  /// Outgoing interface, by its IPv4 address; "" = the system's default multicast route.
  /// The default keeps packets on this machine until the team's Wi-Fi address is set.
  std::string interface_address = "127.0.0.1";
  bool loopback = true;  ///< IP_MULTICAST_LOOP: local listeners hear us.
  std::string key_file = "/etc/twinsight/team.key";  ///< See key.hpp (mode 0600).
  int team_id = 1;                                   ///< 0..65535.
  int observer_id = 1;  ///< 0..65535; this sender's id within the team.
  /// Fault injection (docs/reliability.md): every Nth datagram is addressed to UDP port 0, which the
  /// kernel refuses (EINVAL), so it fails in the socket and counts as a send error. 0 = off.
  int fault_fail_every_n_sends = 0;
};

/// Reads enabled, group, port, ttl, interface_address, loopback, key_file, team_id,
/// observer_id, fault_fail_every_n_sends from `m` (the `pose_output` mapping); checks the
/// group is IPv4 multicast and the interface an IPv4 address; calls m.finish(). Throws
/// config::ConfigError.
PoseOutputConfig parse_pose_output_config(const config::Map& m);
/// The `pose_output:` section's keys.
const config::Section<PoseOutputConfig>& pose_output_config_schema();

enum class SendResult : std::uint8_t {
  kQueued,       ///< Encoded and posted to the network thread.
  kNotOpen,      ///< open() has not succeeded.
  kEncodeError,  ///< Too many robots (> kMaxRobots) or a crypto failure.
  kQueueFull,    ///< Too many datagrams waiting for the network thread; dropped.
};

/// Snapshot of the counters; each field is monotonic.
struct PoseSenderCounters {
  std::uint64_t queued = 0;       ///< send() calls that posted a datagram.
  std::uint64_t sent = 0;         ///< Datagrams the socket accepted.
  std::uint64_t send_errors = 0;  ///< Datagrams the socket refused (error or short write).
  std::uint64_t encode_errors = 0;
  std::uint64_t dropped = 0;  ///< kQueueFull and kNotOpen.
};

class PoseSender {
 public:
  /// Datagrams waiting for the network thread beyond this are dropped (kQueueFull).
  static constexpr std::uint64_t kMaxPending = 64;

  /// `first_seq`: sequence number of the first packet; the default, default_first_seq(), is
  /// derived from CLOCK_REALTIME so that a restarted sender keeps increasing its numbers and
  /// receivers' replay windows accept it.
  PoseSender(boost::asio::io_context& io, PoseOutputConfig config, TeamKey key,
             std::uint64_t first_seq = default_first_seq());
  ~PoseSender();
  PoseSender(const PoseSender&) = delete;
  PoseSender& operator=(const PoseSender&) = delete;

  /// Opens the socket, sets TTL, loopback and outgoing interface. Errors name the setting,
  /// e.g. "pose_output.group: '10.0.0.1' is not an IPv4 multicast address".
  Status open();

  /// Overwrites packet.version/team_id/observer_id/seq from the config and the counter,
  /// encodes, signs and posts it. Never throws or blocks on the network. Thread-safe.
  SendResult send(PosePacket packet);

  [[nodiscard]] PoseSenderCounters counters() const;  ///< Thread-safe.
  /// Sequence number the next send() will use. Thread-safe.
  [[nodiscard]] std::uint64_t next_seq() const;
  [[nodiscard]] const PoseOutputConfig& config() const { return config_; }

  /// CLOCK_REALTIME in microseconds: above every number an earlier run of this sender used,
  /// provided it sent under one packet per microsecond and the clock did not step back.
  static std::uint64_t default_first_seq();

 private:
  struct State;
  PoseOutputConfig config_;
  TeamKey key_;
  std::shared_ptr<State> state_;
  std::atomic<std::uint64_t> next_seq_;
  std::atomic<bool> open_{false};
};

}  // namespace twinsight::pose
