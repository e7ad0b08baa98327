// net::run_flood (behind `twinsight flood`): real datagrams over loopback into the real
// receiver, from a configured and from an unknown sender; bad options are refused.
#include "twinsight/net/flood.hpp"

#include <gtest/gtest.h>

#include <boost/asio/executor_work_guard.hpp>
#include <chrono>
#include <thread>
#include <vector>

#include "net/udp_test_util.hpp"
#include "twinsight/net/heading_receiver.hpp"

namespace twinsight::net {
namespace {

namespace asio = boost::asio;

using testing::wait_for;  // a hang guard, not a timing check

int free_port() {
  asio::io_context io;
  asio::ip::udp::socket s(io, asio::ip::udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  return s.local_endpoint().port();
}

TEST(Flood, ConfiguredSenderHeadingsArriveUnknownSenderIsCounted) {
  asio::io_context io;
  auto guard = asio::make_work_guard(io);
  const int robot_port = free_port();
  HeadingReceiverConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.port = 0;
  cfg.robots = {{4, "127.0.0.1", robot_port}};
  HeadingReceiver rx(io, cfg);
  rx.start();
  std::thread net([&] { io.run(); });

  FloodOptions o;
  o.to_port = rx.local_endpoint().port();
  o.from_port = robot_port;
  o.rate_hz = 2000.0;  // gentle: every datagram should arrive
  o.count = 200;
  o.duration_s = 60.0;
  o.heading_rad = 0.75;
  const FloodResult r = run_flood(o);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message;
  EXPECT_EQ(r.sent, 200U);
  EXPECT_EQ(r.errors, 0U);
  ASSERT_TRUE(wait_for([&] { return rx.counters().headings >= 200; })) << rx.counters().headings;
  std::vector<HeadingUpdate> got;
  rx.drain(got);
  ASSERT_EQ(got.size(), 200U);
  for (const HeadingUpdate& h : got) {
    EXPECT_EQ(h.robot_id, 4);
    EXPECT_NEAR(h.heading_rad, 0.75, 1e-6);
  }

  o.from_port = 0;  // ephemeral: nobody configured it
  o.count = 50;
  const FloodResult stranger = run_flood(o);
  ASSERT_TRUE(stranger.status.is_ok()) << stranger.status.message;
  ASSERT_TRUE(wait_for([&] { return rx.counters().unknown_sender >= 50; }));
  EXPECT_EQ(rx.counters().unknown_sender, 50U);
  EXPECT_EQ(rx.counters().headings, 200U);

  guard.reset();
  rx.stop();
  net.join();
}

TEST(Flood, BadOptionsAreRefusedNamingTheProblem) {
  FloodOptions o;
  o.rate_hz = 0.0;
  EXPECT_FALSE(run_flood(o).status.is_ok());
  o = FloodOptions{};
  o.to_port = 70000;
  EXPECT_FALSE(run_flood(o).status.is_ok());
  o = FloodOptions{};
  o.to_address = "not-an-address";
  const FloodResult r = run_flood(o);
  EXPECT_FALSE(r.status.is_ok());
  EXPECT_NE(r.status.message.find("not-an-address"), std::string::npos) << r.status.message;
  o = FloodOptions{};
  o.from_address = "192.0.2.77";  // TEST-NET: not an address of this machine
  const FloodResult b = run_flood(o);
  EXPECT_FALSE(b.status.is_ok());
  EXPECT_NE(b.status.message.find("cannot bind 192.0.2.77"), std::string::npos)
      << b.status.message;
}

TEST(Flood, StopFlagEndsIt) {
  std::atomic<bool> stop{true};
  FloodOptions o;
  o.to_port = free_port();  // nobody listening: UDP does not care
  o.duration_s = 60.0;
  const FloodResult r = run_flood(o, &stop);
  ASSERT_TRUE(r.status.is_ok());
  EXPECT_EQ(r.sent, 0U);
}

}  // namespace
}  // namespace twinsight::net
