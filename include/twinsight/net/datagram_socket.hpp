// The receive side shared by the UDP receivers (HeadingReceiver, ObserverReceiver): a bound
// socket with one receive armed at a time, sender matching by address and port, and warnings
// rate-limited per kind.
//
// Threads: a DatagramSocket is constructed on any thread (it opens and binds synchronously).
// Its socket, receive buffer and sender endpoint belong to the io_context given (the daemon's
// network thread): on_datagram, on_error and the clock are called there only, one at a time.
// start() and stop() may be called from any thread (they post to that io_context);
// local_endpoint() is fixed at construction and thread-safe. Destroy only after the
// io_context has stopped running handlers of this object. The free functions are pure;
// LogLimit is plain data owned by its caller's thread.
#pragma once
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "twinsight/core/time.hpp"

namespace twinsight::net {

/// `a` with an IPv4-mapped IPv6 address turned into the IPv4 address; others unchanged.
boost::asio::ip::address normalise_address(const boost::asio::ip::address& a);

/// The entry of `senders` (each with members `address`, already normalised, and `port`,
/// 0 = any port) that `from` matches: an exact port beats the first port-0 entry of that
/// address. nullptr when none does.
template <typename Sender>
Sender* match_sender(std::vector<Sender>& senders, const boost::asio::ip::udp::endpoint& from) {
  const boost::asio::ip::address addr = normalise_address(from.address());
  Sender* any_port = nullptr;
  for (Sender& s : senders) {
    if (s.address != addr) continue;
    if (s.port == from.port()) return &s;
    if (s.port == 0 && any_port == nullptr) any_port = &s;
  }
  return any_port;
}

/// One kind of warning's rate limit state: when it was last logged (0 = never) and how many
/// were held back since.
struct LogLimit {
  TimeNs last_log_ns = 0;
  std::uint64_t suppressed = 0;
};

/// Logs "`who`: `what`" as a spdlog warning unless one of this kind went out less than
/// `interval_ns` before `now`, in which case it is only counted; the next one logged says how
/// many were held back. Returns whether it logged.
bool warn_limited(LogLimit& limit, TimeNs now, TimeNs interval_ns, std::string_view who,
                  const std::string& what);

/// Where a receiver binds; `owner` names it in exception messages ("net::HeadingReceiver").
struct DatagramBind {
  std::string owner;
  std::string bind_address;      ///< IPv4 or IPv6 literal.
  int port = 0;                  ///< 0 = an ephemeral port.
  int receive_buffer_bytes = 0;  ///< SO_RCVBUF; 0 = system default.
};

class DatagramSocket {
 public:
  using Clock = std::function<TimeNs()>;
  /// One datagram: its bytes (valid during the call only), sender, arrival time on `clock`.
  /// May throw std::exception; that is reported through OnError and receiving goes on.
  using OnDatagram = std::function<void(std::span<const std::uint8_t> bytes,
                                        const boost::asio::ip::udp::endpoint& from, TimeNs now)>;
  /// A receive error or a failed OnDatagram, described in `what`, at `now`. Must not throw.
  using OnError = std::function<void(const std::string& what, TimeNs now)>;

  /// Opens the socket (SO_REUSEADDR, SO_RCVBUF when asked) and binds it. Throws
  /// std::runtime_error "<owner>: bad bind address <address>:<port>" or
  /// "<owner>: cannot bind <address>:<port>: <reason>".
  DatagramSocket(boost::asio::io_context& io, const DatagramBind& bind, Clock clock,
                 OnDatagram on_datagram, OnError on_error);
  /// Closes the socket.
  ~DatagramSocket();
  DatagramSocket(const DatagramSocket&) = delete;
  DatagramSocket& operator=(const DatagramSocket&) = delete;

  /// Arms the first receive; call once.
  void start();
  /// Closes the socket on the network thread; a pending receive finishes as aborted and is
  /// not re-armed.
  void stop();
  /// The bound endpoint (port resolved when the configured port was 0).
  [[nodiscard]] const boost::asio::ip::udp::endpoint& local_endpoint() const { return local_; }

 private:
  void arm();
  void on_receive(const boost::system::error_code& ec, std::size_t n);

  Clock clock_;
  OnDatagram on_datagram_;
  OnError on_error_;
  boost::asio::ip::udp::socket socket_;
  boost::asio::ip::udp::endpoint local_;
  boost::asio::ip::udp::endpoint from_;
  std::vector<std::uint8_t> buf_;
};

}  // namespace twinsight::net
