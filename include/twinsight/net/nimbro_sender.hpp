// UDP sender of NimbRo datagrams (made by encode_message()), used by the synthetic world's
// live mode: each simulated robot owns one NimbroSender bound to its own local port, so the
// receiver's source-address/port mapping identifies it. Thread-compatible: use one sender
// from one thread at a time. send() is synchronous (UDP send_to) and never throws.
#pragma once
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "twinsight/core/status.hpp"

namespace twinsight::net {

class NimbroSender {
 public:
  /// Opens a UDP socket bound to local_address:local_port (0 = an ephemeral port). Start-up:
  /// throws std::runtime_error naming address and port when that fails.
  NimbroSender(boost::asio::io_context& io, const std::string& local_address = "0.0.0.0",
               std::uint16_t local_port = 0);

  /// Sends the datagrams in order to `to`. Stops at the first error, returning kIoError with
  /// the system message (counted in errors()).
  Status send(const std::vector<std::vector<std::uint8_t>>& datagrams,
              const boost::asio::ip::udp::endpoint& to);

  [[nodiscard]] boost::asio::ip::udp::endpoint local_endpoint() const { return local_; }
  [[nodiscard]] std::uint64_t datagrams_sent() const { return sent_; }
  [[nodiscard]] std::uint64_t errors() const { return errors_; }

  /// "127.0.0.1", 17001 -> endpoint; throws std::invalid_argument on a bad address (start-up).
  static boost::asio::ip::udp::endpoint make_endpoint(const std::string& address,
                                                      std::uint16_t port);

 private:
  boost::asio::ip::udp::socket socket_;
  boost::asio::ip::udp::endpoint local_;
  std::uint64_t sent_ = 0;
  std::uint64_t errors_ = 0;
};

}  // namespace twinsight::net
