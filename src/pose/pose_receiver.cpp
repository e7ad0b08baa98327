#include "twinsight/pose/pose_receiver.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/udp.hpp>

#include "multicast.hpp"

namespace twinsight::pose {

namespace asio = boost::asio;
using asio::ip::udp;

struct PoseReceiver::Impl : std::enable_shared_from_this<PoseReceiver::Impl> {
  Impl(asio::io_context& io, PoseReceiverConfig c, TeamKey k, Handler h)
      : config(std::move(c)), key(std::move(k)), handler(std::move(h)), socket(io) {}

  void start_receive() {
    socket.async_receive_from(
        asio::buffer(buffer), sender,
        [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
          self->on_receive(ec, n);
        });
  }

  void on_receive(const boost::system::error_code& ec, std::size_t n) {
    if (closed) return;
    if (ec == asio::error::operation_aborted) return;
    if (ec) {
      receive_errors.fetch_add(1, std::memory_order_relaxed);
    } else {
      datagrams.fetch_add(1, std::memory_order_relaxed);
      PosePacket p;
      const DecodeResult r = decode_and_check(buffer.data(), n, key.data(), key.size(), replay, p);
      by_result[static_cast<std::size_t>(r)].fetch_add(1, std::memory_order_relaxed);
      if (r == DecodeResult::kOk && handler) {
        handler(p, sender.address().to_string() + ":" + std::to_string(sender.port()));
      }
    }
    if (!closed) start_receive();
  }

  PoseReceiverConfig config;
  TeamKey key;
  Handler handler;
  udp::socket socket;
  udp::endpoint sender;
  // One more than the largest packet, so that an oversized datagram reads as kBadLength
  // instead of being silently truncated to a valid size.
  std::array<std::uint8_t, kMaxPacketSize + 1> buffer{};
  ReplayFilter replay;  ///< Network thread only.
  bool closed = false;  ///< Network thread only.
  std::atomic<std::uint64_t> datagrams{0};
  std::atomic<std::uint64_t> receive_errors{0};
  std::array<std::atomic<std::uint64_t>, kDecodeResultCount> by_result{};
};

std::string format_counters(const PoseReceiverCounters& c) {
  std::string s =
      "accepted=" + std::to_string(c.accepted()) + " rejected=" + std::to_string(c.rejected());
  std::string reasons;
  for (std::size_t i = 1; i < kDecodeResultCount; ++i) {
    if (c.by_result[i] == 0) continue;
    if (!reasons.empty()) reasons += ' ';
    reasons += to_string(static_cast<DecodeResult>(i));
    reasons += '=' + std::to_string(c.by_result[i]);
  }
  if (!reasons.empty()) s += " (" + reasons + ")";
  if (c.receive_errors != 0) s += " receive_errors=" + std::to_string(c.receive_errors);
  return s;
}

PoseReceiver::PoseReceiver(asio::io_context& io, PoseReceiverConfig config, TeamKey key,
                           Handler on_packet)
    : impl_(std::make_shared<Impl>(io, std::move(config), std::move(key), std::move(on_packet))) {}

PoseReceiver::~PoseReceiver() { close(); }

Status PoseReceiver::open() {
  Impl& m = *impl_;
  std::string error;
  const auto group = detail::parse_group(m.config.group, "group", error);
  if (!group) return Status::error(StatusCode::kInvalidInput, error);
  const auto iface = detail::parse_interface(m.config.interface_address, "interface", error);
  if (!iface) return Status::error(StatusCode::kInvalidInput, error);
  if (m.config.port < 1 || m.config.port > 65535) {
    return Status::error(StatusCode::kInvalidInput,
                         "port: " + std::to_string(m.config.port) + " is not in [1, 65535]");
  }
  if (m.key.size() < kMinKeySize) {
    return Status::error(StatusCode::kInvalidInput, "team key has " + std::to_string(m.key.size()) +
                                                        " bytes, expected at least " +
                                                        std::to_string(kMinKeySize));
  }
  boost::system::error_code ec;
  const auto fail = [&](const std::string& what) {
    const std::string msg = what + ": " + ec.message();
    boost::system::error_code ignored;
    m.socket.close(ignored);
    return Status::error(StatusCode::kIoError, msg);
  };
  m.socket.open(udp::v4(), ec);
  if (ec) return fail("cannot open a UDP socket");
  m.socket.set_option(udp::socket::reuse_address(true), ec);
  if (ec) return fail("cannot set SO_REUSEADDR");
  // Bound to the group address, the socket sees only this group's datagrams on the port.
  const udp::endpoint local(*group, static_cast<unsigned short>(m.config.port));
  m.socket.bind(local, ec);
  if (ec) return fail("cannot bind " + m.config.group + ":" + std::to_string(m.config.port));
  m.socket.set_option(asio::ip::multicast::join_group(*group, *iface), ec);
  if (ec) {
    return fail("cannot join " + m.config.group + " on interface '" + m.config.interface_address +
                "'");
  }
  m.closed = false;
  m.start_receive();
  return Status::ok();
}

void PoseReceiver::close() {
  Impl& m = *impl_;
  if (m.closed && !m.socket.is_open()) return;  // idempotent: the destructor after close()
  m.closed = true;
  m.handler = nullptr;
  boost::system::error_code ignored;
  m.socket.close(ignored);
}

PoseReceiverCounters PoseReceiver::counters() const {
  const Impl& m = *impl_;
  PoseReceiverCounters c;
  c.datagrams = m.datagrams.load(std::memory_order_relaxed);
  c.receive_errors = m.receive_errors.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < kDecodeResultCount; ++i) {
    c.by_result[i] = m.by_result[i].load(std::memory_order_relaxed);
  }
  return c;
}

}  // namespace twinsight::pose
