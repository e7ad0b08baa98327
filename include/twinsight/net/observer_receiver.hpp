// UDP receiver of the observer's own state (docs/observer_state.md): on one socket it takes
//   - sensor_msgs/JointState over the NimbRo topic transport (head pan/tilt by joint name),
//   - robotcontrol/RobotHeading over the same transport (the observer's own heading),
//   - the observer-state datagram "TWOS" (net/observer_datagram.hpp) for stacks without ROS,
// from the configured senders only (address, port 0 = any port), and adds every valid sample
// to an ObserverStore. A datagram starting with "TWOS" is decoded as the observer datagram,
// anything else as NimbRo.
//
// Threads: the socket and its handlers run on the io_context given (the daemon's network
// thread), which owns the reassembly state; the store is thread-safe; counters() is
// thread-safe (atomics); start()/stop() may be called from any thread. Handlers never throw;
// every rejected datagram is counted and logged (sender, what, field and value) at most once
// per log_interval_ms per kind.
#pragma once
#include <array>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/net/datagram_socket.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/net/observer_state.hpp"
#include "twinsight/net/reassembler.hpp"

namespace twinsight::net {

/// Where the camera pose comes from (key `observer.mode`).
enum class ObserverMode : std::uint8_t {
  kStatic,  ///< "static": a fixed camera; the camera section's pose and heading (no receiver).
  kState,   ///< "state": a walking robot; the observer's state as received, per frame.
};

struct ObserverSenderEndpoint {
  std::string address;  ///< IPv4 or IPv6 literal.
  int port = 0;         ///< 0 = any port from that address.
};

/// `observer:` section.
struct ObserverConfig {
  ObserverMode mode = ObserverMode::kStatic;
  /// The observer's own robot id: its RobotHeading stream from heading_receiver.robots is
  /// also its heading here. -1 = none (heading only from this receiver's socket).
  int own_robot_id = -1;
  std::string bind_address = "127.0.0.1";
  int port = 17002;  ///< 0 = an ephemeral port (tests).
  std::vector<ObserverSenderEndpoint> senders{{"127.0.0.1", 0}};
  std::string pan_joint = "neck_yaw";     ///< JointState name of the head pan joint.
  std::string tilt_joint = "head_pitch";  ///< JointState name of the head tilt joint.
  double log_interval_ms = 5000.0;
  HeadingStoreConfig store;  ///< `observer.store`: same keys as heading_store.
  ReassemblerConfig reassembly;
};

/// Keys: mode (static|state), own_robot_id [-1, 1e6], bind_address, port [0, 65535], senders
/// (list of {address, port}), pan_joint, tilt_joint, log_interval_ms, store (map, keys of
/// heading_store), reassembly (map). Throws config::ConfigError naming the key path.
ObserverConfig parse_observer_config(const config::Map& m);
/// The `observer:` section's keys.
const config::Section<ObserverConfig>& observer_config_schema();

struct ObserverReceiverCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t unknown_sender = 0;
  std::uint64_t socket_errors = 0;
  std::uint64_t joint_states = 0;        ///< Valid JointState with both head joints.
  std::uint64_t headings = 0;            ///< Valid RobotHeading.
  std::uint64_t observer_datagrams = 0;  ///< Valid TWOS datagrams.
  std::uint64_t bad_nimbro = 0;          ///< Malformed NimbRo datagram or unknown topic/type.
  std::uint64_t bad_joint_state = 0;     ///< Not a valid JointState serialisation.
  std::uint64_t missing_joint = 0;       ///< JointState without pan_joint or tilt_joint.
  std::uint64_t bad_heading = 0;         ///< Not a valid RobotHeading.
  std::uint64_t bad_observer_datagram = 0;  ///< TWOS datagram failing its checks.
  std::uint64_t rejected_values = 0;     ///< Store refused a value (non-finite, range).
  [[nodiscard]] std::uint64_t bad_total() const {
    return bad_nimbro + bad_joint_state + missing_joint + bad_heading + bad_observer_datagram +
           rejected_values;
  }
};

class ObserverReceiver {
 public:
  using Clock = std::function<TimeNs()>;

  /// Opens and binds the socket (start-up: throws std::runtime_error naming address and port,
  /// std::invalid_argument on a bad sender address). `store` must outlive the receiver.
  ObserverReceiver(boost::asio::io_context& io, ObserverConfig cfg, ObserverStore& store,
                   Clock clock = monotonic_now);
  ~ObserverReceiver();
  ObserverReceiver(const ObserverReceiver&) = delete;
  ObserverReceiver& operator=(const ObserverReceiver&) = delete;

  /// Arms the first receive; thread-safe (posts to the io_context).
  void start();
  /// Closes the socket on the network thread.
  void stop();
  [[nodiscard]] boost::asio::ip::udp::endpoint local_endpoint() const {
    return socket_.local_endpoint();
  }
  /// Thread-safe.
  [[nodiscard]] ObserverReceiverCounters counters() const;

  /// The bytes of one datagram from `from`, received at `now` (network thread; exposed for
  /// tests that feed captures without a socket).
  void handle(std::span<const std::uint8_t> bytes, const boost::asio::ip::udp::endpoint& from,
              TimeNs now);

 private:
  struct Sender {
    boost::asio::ip::address address;
    std::uint16_t port;  // 0 = any
    Reassembler reassembler;
  };
  enum LogKind : std::size_t { kLogSocket, kLogUnknown, kLogBad, kLogKinds };
  struct AtomicCounters;

  static std::vector<Sender> make_senders(const ObserverConfig& cfg);
  void on_socket_error(const std::string& what, TimeNs now);
  void handle_observer_datagram(std::span<const std::uint8_t> bytes, const std::string& who,
                                TimeNs now);
  void handle_message(const CompletedMessage& msg, const std::string& who, TimeNs now);
  void add(ObserverInput input, TimeNs now, TimeNs stamp, const ObserverValues& v,
           const std::string& who);
  void log_limited(LogKind kind, TimeNs now, const std::string& what);

  ObserverConfig cfg_;
  ObserverStore& store_;
  std::vector<Sender> senders_;             // network thread only
  std::array<LogLimit, kLogKinds> logs_{};  // network thread only
  std::unique_ptr<AtomicCounters> c_;
  DatagramSocket socket_;  // last: destroyed (closed) first
};

}  // namespace twinsight::net
