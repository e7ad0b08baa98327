// The simulated robots' heading broadcasts on the wire: NimbRo topic transport
// v1 datagrams of robotcontrol/RobotHeading, bz2-compressed as the robots send
// them (built through twinsight::net's codec), and a live sender that emits
// them over UDP when the network model delivers them, one socket (source
// port) per robot, so a receiver cannot tell them from real robots.
// heading_datagrams() is pure; LiveHeadingSender is thread-compatible (owned
// by the thread that drives the World, e.g. the capture thread in live mode).
#pragma once
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/robot_heading.hpp"
#include "twinsight/sim/headings.hpp"

namespace twinsight::sim {

/// The RobotHeading message of a broadcast: stamp = sender clock, heading,
/// orientationPR = yaw quaternion, FYawPR = heading.
net::RobotHeadingMsg heading_message(const HeadingMessage& m);

/// The datagrams of one broadcast (bz2 payload as the robots send it).
std::vector<std::vector<std::uint8_t>> heading_datagrams(const HeadingMessage& m,
                                                         std::uint16_t msg_id,
                                                         std::uint16_t topic_msg_counter);

struct LiveSenderCounters {
  std::uint64_t sent = 0;     ///< Messages sent.
  std::uint64_t dropped = 0;  ///< Lost by the network model (never sent).
  std::uint64_t errors = 0;   ///< Socket errors.
};

class LiveHeadingSender {
 public:
  /// One UDP socket per robot id, bound to 127.0.0.1 (or `local_address`) at
  /// first_source_port + i (0 = ephemeral ports). Throws std::runtime_error at
  /// start-up when a socket cannot be opened.
  LiveHeadingSender(boost::asio::io_context& io, const std::vector<int>& robot_ids,
                    const std::string& dest_address, std::uint16_t dest_port,
                    std::uint16_t first_source_port = 0,
                    const std::string& local_address = "127.0.0.1");

  /// Queues the broadcasts of one World step (lost ones are counted and dropped).
  void enqueue(const std::vector<HeadingMessage>& messages);
  /// Sends every queued message with recv_stamp_ns <= now_ns (sim clock);
  /// returns how many were sent. Never throws. Same as send() over take_due().
  int send_due(TimeNs now_ns);
  /// Removes and returns the queued messages with recv_stamp_ns <= now_ns, oldest first.
  /// Touches only the queue (and `dropped` in enqueue()): a caller may guard the queue and
  /// the sockets with different locks.
  std::vector<HeadingMessage> take_due(TimeNs now_ns);
  /// Sends one message from its robot's socket; counts it as sent or as an error (an unknown
  /// robot id is neither). Touches only the sockets and the `sent` / `errors` counters.
  bool send(const HeadingMessage& m);

  /// The source endpoint of a robot (configure the receiver's robot map with it).
  [[nodiscard]] boost::asio::ip::udp::endpoint source_of(int robot_id) const;
  [[nodiscard]] const LiveSenderCounters& counters() const { return counters_; }

 private:
  struct Robot {
    int id;
    std::unique_ptr<net::NimbroSender> sender;
    std::uint16_t msg_id = 0;
    std::uint16_t counter = 0;
  };
  std::vector<Robot> robots_;
  boost::asio::ip::udp::endpoint dest_;
  std::deque<HeadingMessage> queue_;  ///< Sorted by recv_stamp_ns.
  LiveSenderCounters counters_;
};

}  // namespace twinsight::sim
