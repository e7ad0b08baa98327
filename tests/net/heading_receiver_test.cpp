#include "twinsight/net/heading_receiver.hpp"

#include <gtest/gtest.h>

#include <atomic>

#include "net/fixtures.hpp"
#include "net/udp_test_util.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {
namespace {

namespace asio = boost::asio;
using testing::NetworkThread;
using testing::wait_for;

TEST(HeadingReceiver, LoopbackFixtureHeadingsAndUnknownSender) {
  NetworkThread net;
  asio::io_context sender_io;  // senders are used from this (test) thread only
  NimbroSender robot(sender_io, "127.0.0.1", 0);
  NimbroSender stranger(sender_io, "127.0.0.1", 0);

  HeadingReceiverConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.port = 0;  // ephemeral
  cfg.robots = {{4, "127.0.0.1", robot.local_endpoint().port()}};
  HeadingReceiver rx(net.io(), cfg);
  const auto to = rx.local_endpoint();
  ASSERT_NE(to.port(), 0);
  rx.start();
  net.start();

  const auto dgs = testing::fixture_datagrams("robot_heading_bz2");
  ASSERT_EQ(dgs.size(), 150U);
  std::vector<HeadingUpdate> got;
  // Send in bursts of 10 and drain in between, like the pipeline does once per frame.
  for (std::size_t i = 0; i < dgs.size(); i += 10) {
    std::vector<std::vector<std::uint8_t>> burst(dgs.begin() + static_cast<long>(i),
                                                 dgs.begin() + static_cast<long>(i + 10));
    ASSERT_TRUE(robot.send(burst, to).is_ok());
    ASSERT_TRUE(wait_for([&] { return rx.counters().datagrams >= i + 10; }));
    rx.drain(got);  // may miss the last one being handled; the final drain collects it
  }
  ASSERT_TRUE(stranger.send({dgs[0], dgs[1], dgs[2]}, to).is_ok());
  ASSERT_TRUE(wait_for([&] { return rx.counters().unknown_sender >= 3; }));
  rx.drain(got);

  ASSERT_EQ(got.size(), 150U);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].robot_id, 4);
    EXPECT_EQ(got[i].heading_rad, static_cast<double>(static_cast<float>(0.01 * i)));
    EXPECT_EQ(got[i].sender_stamp_ns, 1'700'000'000'000'000'000LL +
                                          static_cast<TimeNs>(i / 30) * 1'000'000'000LL +
                                          static_cast<TimeNs>(i % 30) * 33'333'333LL);
    EXPECT_EQ(got[i].topic_msg_counter, i + 1);
    EXPECT_GT(got[i].recv_ns, 0);
  }
  const HeadingReceiverCounters c = rx.counters();
  EXPECT_EQ(c.datagrams, 153U);
  EXPECT_EQ(c.unknown_sender, 3U);
  EXPECT_EQ(c.reassembled, 150U);
  EXPECT_EQ(c.headings, 150U);
  EXPECT_EQ(c.bad_header + c.bad_payload + c.bad_message + c.socket_errors, 0U);

  rx.stop();
  net.finish();
}

TEST(HeadingReceiver, DrainsIntoTheStoreAndCountsForeignData) {
  NetworkThread net;
  asio::io_context sender_io;
  NimbroSender robot(sender_io, "127.0.0.1", 0);
  HeadingReceiverConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.port = 0;
  cfg.robots = {{2, "127.0.0.1", 0}};  // any port from 127.0.0.1
  HeadingReceiver rx(net.io(), cfg);
  rx.start();
  net.start();
  const auto to = rx.local_endpoint();

  // A foreign topic, a truncated and an oversized datagram, then 5 good headings.
  const auto big = testing::fixture_datagrams("large_fragmented");
  ASSERT_TRUE(robot.send({big[0], big[1]}, to).is_ok());
  std::vector<std::uint8_t> truncated(big[0].begin(), big[0].begin() + 50);
  std::vector<std::uint8_t> oversized(2000, 0);
  ASSERT_TRUE(robot.send({truncated, oversized}, to).is_ok());
  for (std::uint16_t i = 0; i < 5; ++i) {
    RobotHeadingMsg h;
    h.stamp_sec = 100;
    h.stamp_nsec = i * 33'000'000U;
    h.heading = 0.1F * static_cast<float>(i);
    OutgoingMessage m{std::string(kRobotHeadingTopic), std::string(kRobotHeadingType),
                      kRobotHeadingMd5, i, static_cast<std::uint16_t>(i + 1), true, serialize(h)};
    ASSERT_TRUE(robot.send(encode_message(m), to).is_ok());
  }
  // `headings` counts after the inbox push, and datagrams are handled in order.
  ASSERT_TRUE(wait_for([&] { return rx.counters().headings >= 5; }));
  HeadingStore store;
  EXPECT_EQ(rx.drain(store), 5U);
  EXPECT_EQ(store.robots(), std::vector<int>{2});
  EXPECT_EQ(store.size(2), 5U);
  const auto c = rx.counters();
  EXPECT_EQ(c.unknown_topic, 1U);
  EXPECT_EQ(c.dropped_rejected + c.fragments_stored, 1U);
  EXPECT_EQ(c.bad_header, 2U);
  EXPECT_EQ(c.headings, 5U);
  EXPECT_EQ(rx.drain(store), 0U);  // the inbox was swapped out
  rx.stop();
  net.finish();
}

// Real UDP on loopback; arrival stamps come from an injected clock the test advances between
// datagrams (each waited for), so rates and ages are exact.
TEST(HeadingReceiver, StreamsGiveRateAgeAndStaleFromArrivalStamps) {
  NetworkThread net;
  asio::io_context sender_io;
  NimbroSender robot1(sender_io, "127.0.0.1", 0);
  NimbroSender robot2(sender_io, "127.0.0.1", 0);
  NimbroSender stranger(sender_io, "127.0.0.1", 0);
  HeadingReceiverConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.port = 0;
  cfg.rate_window_ms = 2000.0;
  cfg.robots = {{1, "127.0.0.1", robot1.local_endpoint().port()},
                {2, "127.0.0.1", robot2.local_endpoint().port()},
                {3, "127.0.0.1", 1}};  // configured, never heard
  std::atomic<TimeNs> clock{0};
  HeadingReceiver rx(net.io(), cfg, [&clock] { return clock.load(); });
  rx.start();
  net.start();
  const auto to = rx.local_endpoint();
  constexpr TimeNs kMs = 1'000'000;
  std::uint64_t expected = 0;
  auto send = [&](NimbroSender& s, std::uint16_t n, TimeNs at) {
    clock = at;
    RobotHeadingMsg h;
    h.stamp_sec = 100 + n;
    h.heading = 0.5F;
    ASSERT_TRUE(s.send(encode_message(make_robot_heading_message(h, n, n)), to).is_ok());
    ++expected;
    ASSERT_TRUE(wait_for([&] { return rx.counters().headings >= expected; }));
  };
  send(robot2, 1, 1000 * kMs);
  for (std::uint16_t i = 0; i <= 20; ++i) send(robot1, i + 1, 1000 * kMs + i * 50 * kMs);  // 20 Hz
  // A stranger's datagrams are counted apart and touch no stream.
  clock = 2000 * kMs;
  RobotHeadingMsg h;
  ASSERT_TRUE(stranger.send(encode_message(make_robot_heading_message(h, 1, 1)), to).is_ok());
  ASSERT_TRUE(wait_for([&] { return rx.counters().unknown_sender >= 1; }));

  const std::vector<HeadingStream> s = rx.streams(2000 * kMs, 500.0);
  ASSERT_EQ(s.size(), 3U);
  EXPECT_EQ(s[0].robot_id, 1);
  EXPECT_EQ(s[0].state, StreamState::kFresh);
  EXPECT_DOUBLE_EQ(s[0].rate_hz, 20.0);  // 20 arrivals after the first, over 1 s
  EXPECT_DOUBLE_EQ(s[0].age_ms, 0.0);
  EXPECT_EQ(s[0].headings, 21U);
  EXPECT_EQ(s[1].robot_id, 2);
  EXPECT_EQ(s[1].state, StreamState::kStale);
  EXPECT_DOUBLE_EQ(s[1].age_ms, 1000.0);
  EXPECT_DOUBLE_EQ(s[1].rate_hz, 0.0);
  EXPECT_EQ(s[2].robot_id, 3);
  EXPECT_EQ(s[2].state, StreamState::kNeverHeard);
  // Two seconds later robot 1 is stale too, its window empty.
  const std::vector<HeadingStream> later = rx.streams(4000 * kMs, 500.0);
  EXPECT_EQ(later[0].state, StreamState::kStale);
  EXPECT_DOUBLE_EQ(later[0].rate_hz, 0.0);
  EXPECT_DOUBLE_EQ(later[0].age_ms, 2000.0);
  EXPECT_EQ(rx.counters().unknown_sender, 1U);
  rx.stop();
  net.finish();
}

TEST(HeadingReceiver, RateWindowKeyIsReadAndRangeChecked) {
  EXPECT_DOUBLE_EQ(
      parse_heading_receiver_config(config::Map::load_string("rate_window_ms: 5000\n", "t.yaml"))
          .rate_window_ms,
      5000.0);
  EXPECT_THROW(
      parse_heading_receiver_config(config::Map::load_string("rate_window_ms: 50\n", "t.yaml")),
      config::ConfigError);
}

TEST(HeadingReceiver, ConfigParse) {
  const auto c = parse_heading_receiver_config(config::Map::load_string(
      "port: 17002\nrobots:\n  - {id: 1, address: 10.0.0.11}\n"
      "  - {id: 2, address: 10.0.0.12, port: 40000}\nreassembly: {max_pending_messages: 16}\n",
      "t.yaml"));
  EXPECT_EQ(c.port, 17002);
  ASSERT_EQ(c.robots.size(), 2U);
  EXPECT_EQ(c.robots[0].port, 0);
  EXPECT_EQ(c.robots[1].port, 40000);
  EXPECT_EQ(c.reassembly.max_pending_messages, 16);
  EXPECT_EQ(parse_heading_receiver_config(config::Map::load_string("{}", "t")).port, 17001);
  for (const char* bad : {"robots:\n  - {id: 1, address: not.an.ip}\n",
                          "robots:\n  - {id: 1, address: 10.0.0.1}\n  - {id: 1, address: 10.0.0.2}\n",
                          "robots:\n  - {id: 1, address: 10.0.0.1}\n  - {id: 2, address: 10.0.0.1}\n",
                          "robots:\n  - {address: 10.0.0.1}\n", "bind_address: x\n",
                          "port: 70000\n"}) {
    EXPECT_THROW(parse_heading_receiver_config(config::Map::load_string(bad, "t.yaml")),
                 config::ConfigError)
        << bad;
  }
}

TEST(HeadingReceiver, BindFailureNamesTheAddress) {
  asio::io_context io;
  HeadingReceiverConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.port = 0;
  HeadingReceiver first(io, cfg);
  cfg.port = first.local_endpoint().port();
  // SO_REUSEADDR on UDP lets a second bind succeed on Linux only for multicast-style sharing;
  // use an address we do not own instead.
  cfg.bind_address = "192.0.2.1";  // TEST-NET-1
  try {
    HeadingReceiver second(io, cfg);
    FAIL() << "bind to a foreign address succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("192.0.2.1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twinsight::net
