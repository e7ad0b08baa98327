#include "twinsight/net/flood.hpp"

#include <algorithm>
#include <boost/asio/buffer.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <cmath>
#include <exception>
#include <thread>

#include "twinsight/core/time.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {

namespace asio = boost::asio;
using asio::ip::udp;

FloodResult run_flood(const FloodOptions& o, const std::atomic<bool>* stop) {
  FloodResult r;
  if (!(o.rate_hz > 0.0) || o.rate_hz > 1e7 || !(o.duration_s >= 0.0) || o.to_port < 1 ||
      o.to_port > 65535 || o.from_port < 0 || o.from_port > 65535) {
    r.status = Status::error(StatusCode::kInvalidInput,
                             "flood: rate_hz in (0, 1e7], duration_s >= 0, ports in range");
    return r;
  }
  asio::io_context io;
  udp::socket socket(io);
  udp::endpoint to;
  try {
    to = NimbroSender::make_endpoint(o.to_address, static_cast<std::uint16_t>(o.to_port));
    const udp::endpoint from =
        NimbroSender::make_endpoint(o.from_address, static_cast<std::uint16_t>(o.from_port));
    boost::system::error_code ec;
    socket.open(from.protocol(), ec);
    if (!ec) socket.bind(from, ec);
    if (ec) {
      r.status = Status::error(StatusCode::kIoError, "flood: cannot bind " + o.from_address + ":" +
                                                         std::to_string(o.from_port) + ": " +
                                                         ec.message());
      return r;
    }
  } catch (const std::exception& e) {
    r.status = Status::error(StatusCode::kInvalidInput, std::string("flood: ") + e.what());
    return r;
  }
  RobotHeadingMsg msg;
  msg.heading = static_cast<float>(o.heading_rad);
  msg.fyaw_pr = msg.heading;
  msg.orientation_pr[2] = std::sin(o.heading_rad / 2.0);
  msg.orientation_pr[3] = std::cos(o.heading_rad / 2.0);
  const TimeNs offset_ns = from_seconds(o.stamp_offset_s);
  std::uint16_t msg_id = 0;
  std::uint16_t topic_counter = 0;

  using SteadyClock = std::chrono::steady_clock;
  const auto start = SteadyClock::now();
  const auto step = std::chrono::milliseconds(1);
  auto next = start;
  std::uint64_t attempted = 0;
  for (;;) {
    const double t = std::chrono::duration<double>(SteadyClock::now() - start).count();
    if (t >= o.duration_s || (o.count > 0 && attempted >= o.count) ||
        (stop != nullptr && stop->load(std::memory_order_relaxed))) {
      break;
    }
    auto due = static_cast<std::uint64_t>(std::floor(t * o.rate_hz)) + 1;
    if (o.count > 0) due = std::min(due, o.count);
    while (attempted < due) {
      const TimeNs stamp = std::max<TimeNs>(0, monotonic_now() + offset_ns);
      msg.stamp_sec = static_cast<std::uint32_t>(stamp / 1'000'000'000);
      msg.stamp_nsec = static_cast<std::uint32_t>(stamp % 1'000'000'000);
      ++msg_id;
      ++topic_counter;
      if (topic_counter == 0) topic_counter = 1;
      const auto datagrams = encode_message(
          make_robot_heading_message(msg, msg_id, topic_counter, /*compress_bz2=*/false));
      for (const auto& d : datagrams) {
        boost::system::error_code ec;
        socket.send_to(asio::buffer(d), to, 0, ec);
        if (ec) {
          ++r.errors;
        } else {
          ++r.sent;
        }
      }
      ++attempted;
    }
    next += step;
    std::this_thread::sleep_until(next);
  }
  r.elapsed_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
  r.status = Status::ok();
  return r;
}

}  // namespace twinsight::net
