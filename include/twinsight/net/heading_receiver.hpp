// UDP receiver of the robots' NimbRo heading broadcasts (docs/nimbro.md).
//
// Threads: the socket and its handlers run on the io_context the caller gives (the daemon's
// network thread); reassembly state is owned by that thread. Completed, validated headings go
// into an inbox: a mutex-protected vector, swapped out whole by drain(), which the pipeline
// thread calls once per frame to move them into its HeadingStore. drain() and counters() are
// thread-safe; start()/stop() may be called from any thread. Each configured robot's heading
// stream (arrival stamps of its valid headings over rate_window_ms) is kept under its own
// mutex; streams() is thread-safe. Handlers never throw; errors
// are counted (atomics) and logged through spdlog at most once per log_interval_ms per kind.
// The sender of a datagram is identified only by its source address and port, matched
// against the configured robots (an exact port beats port 0 = any port from that address);
// anything else is counted as unknown_sender and dropped.
#pragma once
#include <array>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/net/datagram_socket.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/net/stream_rate.hpp"

namespace twinsight::net {

struct RobotEndpoint {
  int id = 0;            ///< The robot's team id (used by ident).
  std::string address;   ///< Its IP address (v4 or v6 literal).
  int port = 0;          ///< Its source port; 0 = any port from that address.
};

struct HeadingReceiverConfig {
  std::string bind_address = "0.0.0.0";
  int port = 17001;                   ///< The robots' launch files use 17001 (reference: 5050).
  /// The demo's three loopback robots (source sim:crossing).
  std::vector<RobotEndpoint> robots{
      {1, "127.0.0.1", 17101}, {2, "127.0.0.1", 17102}, {3, "127.0.0.1", 17103}};
  int inbox_capacity = 4096;          ///< Headings held between two drains; newer ones dropped.
  int receive_buffer_bytes = 0;       ///< SO_RCVBUF; 0 = system default.
  double log_interval_ms = 5000.0;    ///< Rate limit of warnings, per kind.
  double rate_window_ms = 2000.0;     ///< Window of the per-robot heading rate (streams()).
  ReassemblerConfig reassembly;
};

/// Keys: bind_address, port, robots (list of {id, address, port}), inbox_capacity,
/// receive_buffer_bytes, log_interval_ms, rate_window_ms, reassembly (map,
/// parse_reassembler_config). Throws config::ConfigError on a bad address, a duplicate robot id or
/// duplicate address/port pair.
HeadingReceiverConfig parse_heading_receiver_config(const config::Map& m);
/// Fails `key` of `m` unless `value` is an IPv4 or IPv6 address literal.
void check_address(const config::Map& m, const std::string& key, const std::string& value);
/// The `heading_receiver:` section's keys.
const config::Section<HeadingReceiverConfig>& heading_receiver_config_schema();

/// One validated heading, as handed to the pipeline thread.
struct HeadingUpdate {
  int robot_id = 0;
  TimeNs recv_ns = 0;          ///< Local receive time of the completing datagram.
  TimeNs sender_stamp_ns = 0;  ///< Message stamp, sender clock.
  double heading_rad = 0.0;    ///< As sent (RobotHeading.heading).
  std::uint16_t topic_msg_counter = 0;
};

/// Snapshot of the receiver's counters (each read atomically; not one consistent instant).
struct HeadingReceiverCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t unknown_sender = 0;
  std::uint64_t socket_errors = 0;
  std::uint64_t headings = 0;         ///< Put into the inbox.
  std::uint64_t inbox_overflow = 0;
  std::uint64_t bad_message = 0;      ///< Complete message, but not a valid RobotHeading.
  // Reassembly outcomes, summed over senders.
  std::uint64_t fragments_stored = 0;
  std::uint64_t reassembled = 0;
  std::uint64_t bad_header = 0;
  std::uint64_t unknown_topic = 0;
  std::uint64_t bad_type = 0;
  std::uint64_t dropped_duplicate = 0;
  std::uint64_t dropped_rejected = 0;
  std::uint64_t bad_fragment = 0;
  std::uint64_t too_large = 0;
  std::uint64_t bad_payload = 0;
  std::uint64_t dropped_repeated_counter = 0;
  std::uint64_t dropped_stale_counter = 0;
  std::uint64_t dropped_incomplete_evicted = 0;
  std::uint64_t counter_resets = 0;
};

class HeadingReceiver {
 public:
  using Clock = std::function<TimeNs()>;

  /// Opens and binds the socket (start-up: throws std::runtime_error naming the address and
  /// port on failure, std::invalid_argument on a bad robot address). Receiving begins at
  /// start(). `clock` stamps arrivals (default monotonic_now) and is called on the network
  /// thread. Destroy only after the io_context has stopped running handlers of this object.
  HeadingReceiver(boost::asio::io_context& io, HeadingReceiverConfig cfg,
                  Clock clock = monotonic_now);
  ~HeadingReceiver();
  HeadingReceiver(const HeadingReceiver&) = delete;
  HeadingReceiver& operator=(const HeadingReceiver&) = delete;

  /// Sees every received datagram on the network thread, before reassembly: its bytes,
  /// arrival time, sender and the robot id it matched (-1: unknown sender). Must return at
  /// once (the recorder only queues a copy). Set before start(); empty = none.
  using DatagramTap = std::function<void(std::span<const std::uint8_t> bytes, TimeNs recv_ns,
                                         const boost::asio::ip::udp::endpoint& from,
                                         int robot_id)>;
  void set_datagram_tap(DatagramTap tap) { tap_ = std::move(tap); }

  /// Sees every valid heading of robot `robot_id` on the network thread, as it goes into the
  /// inbox (the observer's own heading stream into its ObserverStore). Must return at once.
  /// Set before start(); empty = none.
  using HeadingTap = std::function<void(const HeadingUpdate&)>;
  void set_heading_tap(int robot_id, HeadingTap tap) {
    heading_tap_id_ = robot_id;
    heading_tap_ = std::move(tap);
  }

  /// Arms the first receive; call once. Thread-safe (posts to the io_context).
  void start();
  /// Closes the socket on the network thread; pending handlers finish as aborted.
  void stop();

  /// The bound endpoint (port resolved when config port was 0). Thread-safe.
  [[nodiscard]] boost::asio::ip::udp::endpoint local_endpoint() const {
    return socket_.local_endpoint();
  }

  /// Moves every heading received since the last drain into `store`; returns how many it
  /// accepted (AddResult kOk or kClockReset). Thread-safe; meant for the pipeline thread.
  std::size_t drain(HeadingStore& store);
  /// Appends the pending headings to `out`; returns how many. Thread-safe.
  std::size_t drain(std::vector<HeadingUpdate>& out);

  /// Thread-safe.
  [[nodiscard]] HeadingReceiverCounters counters() const;

  /// Each configured robot's heading stream at now_ns, in configuration order: the rate of its
  /// valid headings over rate_window_ms (arrival stamps from the receiver's clock), the age of
  /// the newest, stale when that is older than stale_after_ms. Thread-safe.
  [[nodiscard]] std::vector<HeadingStream> streams(TimeNs now_ns, double stale_after_ms) const;

 private:
  struct Sender {
    int robot_id;
    boost::asio::ip::address address;
    std::uint16_t port;  // 0 = any
    Reassembler reassembler;
    std::uint64_t datagrams = 0;  // network thread only
    StreamWindow stream;          // guarded by streams_mutex_
  };
  enum LogKind : std::size_t { kLogSocket, kLogUnknownSender, kLogBadData, kLogOverflow, kLogKinds };

  static std::vector<Sender> make_senders(const HeadingReceiverConfig& cfg);
  void on_socket_error(const std::string& what, TimeNs now);
  void handle_datagram(std::span<const std::uint8_t> bytes,
                       const boost::asio::ip::udp::endpoint& from, TimeNs now);
  /// A valid heading: into its robot's stream and the inbox (network thread).
  void deliver(Sender& s, const HeadingUpdate& u, TimeNs now);
  void log_limited(LogKind kind, TimeNs now, const std::string& what);

  HeadingReceiverConfig cfg_;
  DatagramTap tap_;
  int heading_tap_id_ = -1;
  HeadingTap heading_tap_;
  // Network thread only:
  std::vector<Sender> senders_;
  std::array<LogLimit, kLogKinds> logs_{};
  mutable std::mutex streams_mutex_;  // guards each Sender::stream
  // Inbox (guarded by inbox_mutex_):
  std::mutex inbox_mutex_;
  std::vector<HeadingUpdate> inbox_;
  // Counters: written on the network thread, read anywhere.
  struct AtomicCounters;
  std::unique_ptr<AtomicCounters> c_;
  DatagramSocket socket_;  // last: destroyed (closed) first
};

}  // namespace twinsight::net
