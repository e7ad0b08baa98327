#include "twinsight/net/datagram_socket.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <stdexcept>
#include <utility>

namespace twinsight::net {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {
constexpr std::size_t kRecvBufferBytes = 65536;  // > any UDP datagram: oversize is detectable
}  // namespace

asio::ip::address normalise_address(const asio::ip::address& a) {
  if (a.is_v6() && a.to_v6().is_v4_mapped()) {
    return asio::ip::make_address_v4(asio::ip::v4_mapped, a.to_v6());
  }
  return a;
}

bool warn_limited(LogLimit& limit, TimeNs now, TimeNs interval_ns, std::string_view who,
                  const std::string& what) {
  if (limit.last_log_ns != 0 && now - limit.last_log_ns < interval_ns) {
    ++limit.suppressed;
    return false;
  }
  if (limit.suppressed > 0) {
    spdlog::warn("{}: {} (and {} similar since the last report)", who, what, limit.suppressed);
  } else {
    spdlog::warn("{}: {}", who, what);
  }
  limit.suppressed = 0;
  limit.last_log_ns = now == 0 ? 1 : now;
  return true;
}

DatagramSocket::DatagramSocket(asio::io_context& io, const DatagramBind& bind, Clock clock,
                               OnDatagram on_datagram, OnError on_error)
    : clock_(std::move(clock)),
      on_datagram_(std::move(on_datagram)),
      on_error_(std::move(on_error)),
      socket_(io),
      buf_(kRecvBufferBytes) {
  boost::system::error_code ec;
  const std::string where = bind.bind_address + ":" + std::to_string(bind.port);
  const auto bind_addr = asio::ip::make_address(bind.bind_address, ec);
  if (ec) throw std::runtime_error(bind.owner + ": bad bind address " + where);
  const udp::endpoint ep(bind_addr, static_cast<std::uint16_t>(bind.port));
  socket_.open(ep.protocol(), ec);
  if (!ec) socket_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec && bind.receive_buffer_bytes > 0) {
    socket_.set_option(asio::socket_base::receive_buffer_size(bind.receive_buffer_bytes), ec);
  }
  if (!ec) socket_.bind(ep, ec);
  if (ec) throw std::runtime_error(bind.owner + ": cannot bind " + where + ": " + ec.message());
  local_ = socket_.local_endpoint(ec);
}

DatagramSocket::~DatagramSocket() {
  boost::system::error_code ec;
  socket_.close(ec);
}

void DatagramSocket::start() {
  asio::post(socket_.get_executor(), [this] { arm(); });
}

void DatagramSocket::stop() {
  asio::post(socket_.get_executor(), [this] {
    boost::system::error_code ec;
    socket_.close(ec);
  });
}

void DatagramSocket::arm() {
  if (!socket_.is_open()) return;
  socket_.async_receive_from(
      asio::buffer(buf_), from_,
      [this](const boost::system::error_code& ec, std::size_t n) { on_receive(ec, n); });
}

void DatagramSocket::on_receive(const boost::system::error_code& ec, std::size_t n) {
  if (ec == asio::error::operation_aborted || !socket_.is_open()) return;
  const TimeNs now = clock_();
  if (ec) {
    on_error_("receive error: " + ec.message(), now);
  } else {
    try {
      on_datagram_(std::span<const std::uint8_t>(buf_.data(), n), from_, now);
    } catch (const std::exception& e) {  // never escapes into the io_context
      on_error_(std::string("datagram handling failed: ") + e.what(), now);
    }
  }
  arm();
}

}  // namespace twinsight::net
