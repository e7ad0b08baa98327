#include "twinsight/net/nimbro_sender.hpp"

#include <boost/asio/buffer.hpp>
#include <stdexcept>

namespace twinsight::net {

namespace asio = boost::asio;
using asio::ip::udp;

udp::endpoint NimbroSender::make_endpoint(const std::string& address, std::uint16_t port) {
  boost::system::error_code ec;
  const auto a = asio::ip::make_address(address, ec);
  if (ec) throw std::invalid_argument("net: bad IP address '" + address + "'");
  return {a, port};
}

NimbroSender::NimbroSender(asio::io_context& io, const std::string& local_address,
                           std::uint16_t local_port)
    : socket_(io) {
  const udp::endpoint ep = make_endpoint(local_address, local_port);
  boost::system::error_code ec;
  socket_.open(ep.protocol(), ec);
  if (!ec) socket_.bind(ep, ec);
  if (ec) {
    throw std::runtime_error("net::NimbroSender: cannot bind " + local_address + ":" +
                             std::to_string(local_port) + ": " + ec.message());
  }
  local_ = socket_.local_endpoint(ec);
}

Status NimbroSender::send(const std::vector<std::vector<std::uint8_t>>& datagrams,
                          const udp::endpoint& to) {
  for (const auto& d : datagrams) {
    boost::system::error_code ec;
    socket_.send_to(asio::buffer(d), to, 0, ec);
    if (ec) {
      ++errors_;
      return Status::error(StatusCode::kIoError, "send_to " + to.address().to_string() + ":" +
                                                     std::to_string(to.port()) + ": " +
                                                     ec.message());
    }
    ++sent_;
  }
  return Status::ok();
}

}  // namespace twinsight::net
