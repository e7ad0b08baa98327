// The receive side shared by the UDP receivers: address normalisation, sender matching, the
// rate-limited warning and the socket over real loopback UDP.
#include "twinsight/net/datagram_socket.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "net/udp_test_util.hpp"

namespace twinsight::net {
namespace {

namespace asio = boost::asio;
using asio::ip::udp;
using testing::NetworkThread;
using testing::wait_for;

struct Entry {
  asio::ip::address address;
  std::uint16_t port;
  int id;
};

TEST(DatagramSocket, NormaliseAddressUnmapsIpv4MappedIpv6Only) {
  EXPECT_EQ(normalise_address(asio::ip::make_address("::ffff:10.0.0.7")),
            asio::ip::make_address("10.0.0.7"));
  EXPECT_EQ(normalise_address(asio::ip::make_address("10.0.0.7")),
            asio::ip::make_address("10.0.0.7"));
  EXPECT_EQ(normalise_address(asio::ip::make_address("::1")), asio::ip::make_address("::1"));
}

TEST(DatagramSocket, MatchSenderPrefersAnExactPortOverAnyPort) {
  const auto a = asio::ip::make_address("10.0.0.7");
  std::vector<Entry> senders = {
      {a, 0, 1}, {a, 0, 2}, {a, 5000, 3}, {asio::ip::make_address("10.0.0.8"), 5001, 4}};
  EXPECT_EQ(match_sender(senders, udp::endpoint(a, 5000))->id, 3);
  EXPECT_EQ(match_sender(senders, udp::endpoint(a, 5001))->id, 1);  // first port-0 entry
  EXPECT_EQ(
      match_sender(senders, udp::endpoint(asio::ip::make_address("::ffff:10.0.0.7"), 5000))->id, 3);
  EXPECT_EQ(match_sender(senders, udp::endpoint(asio::ip::make_address("10.0.0.8"), 5000)),
            nullptr);
  EXPECT_EQ(match_sender(senders, udp::endpoint(asio::ip::make_address("10.0.0.9"), 5000)),
            nullptr);
}

TEST(DatagramSocket, WarnLimitedHoldsBackWithinTheIntervalAndCounts) {
  LogLimit l;
  const TimeNs interval = 1'000'000'000;
  EXPECT_TRUE(warn_limited(l, 0, interval, "test", "first"));  // now 0 still counts as logged
  EXPECT_EQ(l.last_log_ns, 1);
  EXPECT_FALSE(warn_limited(l, 500'000'000, interval, "test", "held"));
  EXPECT_FALSE(warn_limited(l, 999'999'999, interval, "test", "held"));
  EXPECT_EQ(l.suppressed, 2U);
  EXPECT_TRUE(warn_limited(l, 1'000'000'001, interval, "test", "again"));
  EXPECT_EQ(l.suppressed, 0U);
  EXPECT_EQ(l.last_log_ns, 1'000'000'001);
}

TEST(DatagramSocket, BadBindAddressAndBusyPortThrowNamingTheOwner) {
  asio::io_context io;
  const auto ignore = [](std::span<const std::uint8_t>, const udp::endpoint&, TimeNs) {};
  const auto no_error = [](const std::string&, TimeNs) {};
  try {
    DatagramSocket s(io, {"net::Test", "not-an-address", 0, 0}, monotonic_now, ignore, no_error);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "net::Test: bad bind address not-an-address:0");
  }
  // SO_REUSEADDR does not let a second unicast UDP socket take a port bound without it.
  udp::socket taken(io, udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  const int port = taken.local_endpoint().port();
  try {
    DatagramSocket s(io, {"net::Test", "127.0.0.1", port, 0}, monotonic_now, ignore, no_error);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  "net::Test: cannot bind 127.0.0.1:" + std::to_string(port) + ": ", 0),
              0U)
        << e.what();
  }
}

TEST(DatagramSocket, DeliversDatagramsAndReportsAHandlerFailureThenGoesOn) {
  NetworkThread net;
  std::mutex m;
  std::vector<std::string> got;
  std::vector<std::string> errors;
  std::atomic<int> calls{0};
  DatagramSocket s(
      net.io(), {"net::Test", "127.0.0.1", 0, 1 << 16}, [] { return TimeNs{42}; },
      [&](std::span<const std::uint8_t> bytes, const udp::endpoint& from, TimeNs now) {
        ++calls;
        EXPECT_EQ(now, 42);
        EXPECT_EQ(from.address(), asio::ip::make_address("127.0.0.1"));
        const std::string text(bytes.begin(), bytes.end());
        if (text == "throw") throw std::runtime_error("boom");
        const std::lock_guard<std::mutex> lock(m);
        got.push_back(text);
      },
      [&](const std::string& what, TimeNs now) {
        EXPECT_EQ(now, 42);
        const std::lock_guard<std::mutex> lock(m);
        errors.push_back(what);
      });
  const udp::endpoint to = s.local_endpoint();
  ASSERT_NE(to.port(), 0);
  s.start();
  net.start();
  asio::io_context send_io;
  udp::socket tx(send_io, udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  const std::vector<std::string> texts = {"one", "throw", "two"};
  for (std::size_t i = 0; i < texts.size(); ++i) {
    tx.send_to(asio::buffer(texts[i]), to);
    ASSERT_TRUE(wait_for([&] { return calls.load() == static_cast<int>(i + 1); }));
  }
  s.stop();
  net.finish();  // stop() closed the socket: the io_context runs out of work
  EXPECT_EQ(got, (std::vector<std::string>{"one", "two"}));
  EXPECT_EQ(errors, (std::vector<std::string>{"datagram handling failed: boom"}));
}

}  // namespace
}  // namespace twinsight::net
