#include "twinsight/sim/broadcast.hpp"

#include <gtest/gtest.h>

#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <thread>

#include "twinsight/net/reassembler.hpp"

namespace twinsight::sim {
namespace {

TEST(Broadcast, DatagramsDecodeWithTheProjectsNimbroDecoder) {
  HeadingMessage m;
  m.robot_id = 2;
  m.sender_stamp_ns = 1234'567'890'123;
  m.heading_rad = -2.5;
  const auto datagrams = heading_datagrams(m, 7, 3);
  ASSERT_EQ(datagrams.size(), 1U);
  EXPECT_LE(datagrams[0].size(), 1444U);
  net::Reassembler r(
      {}, {net::TopicSpec{std::string(net::kRobotHeadingTopic), std::string(net::kRobotHeadingType),
                          net::kRobotHeadingMd5}});
  net::CompletedMessage out;
  ASSERT_EQ(r.push(datagrams[0], 0, out), net::PushResult::kComplete);
  EXPECT_EQ(out.flags & 1U, 1U);  // bz2, as the robots send it
  EXPECT_EQ(out.topic_msg_counter, 3);
  net::RobotHeadingMsg h;
  ASSERT_EQ(net::deserialize(out.payload, h), net::RobotHeadingResult::kOk);
  EXPECT_EQ(net::stamp_ns(h), m.sender_stamp_ns);
  EXPECT_FLOAT_EQ(h.heading, -2.5F);
}

TEST(Broadcast, LiveSenderDeliversOverLoopbackInTimeOrder) {
  boost::asio::io_context io;
  boost::asio::ip::udp::socket rx(
      io, boost::asio::ip::udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  const auto port = rx.local_endpoint().port();
  LiveHeadingSender tx(io, {1, 2}, "127.0.0.1", port);
  std::vector<HeadingMessage> msgs(3);
  msgs[0] = {1, 100, 300, 100, 0.5, false};
  msgs[1] = {2, 110, 200, 110, 1.5, false};
  msgs[2] = {1, 120, 150, 120, 2.5, true};  // lost: never sent
  tx.enqueue(msgs);
  EXPECT_EQ(tx.send_due(199), 0);
  EXPECT_EQ(tx.send_due(250), 1);
  EXPECT_EQ(tx.send_due(1000), 1);
  EXPECT_EQ(tx.counters().dropped, 1U);
  std::vector<std::uint8_t> buf(2000);
  boost::asio::ip::udp::endpoint from;
  net::Reassembler r1, r2;  // one per source, as the receiver keeps them
  net::CompletedMessage out;
  const std::size_t n1 = rx.receive_from(boost::asio::buffer(buf), from);
  EXPECT_EQ(from.port(), tx.source_of(2).port());  // robot 2's broadcast arrived first
  ASSERT_EQ(r2.push(std::span<const std::uint8_t>(buf.data(), n1), 0, out),
            net::PushResult::kComplete);
  const std::size_t n2 = rx.receive_from(boost::asio::buffer(buf), from);
  EXPECT_EQ(from.port(), tx.source_of(1).port());
  ASSERT_EQ(r1.push(std::span<const std::uint8_t>(buf.data(), n2), 0, out),
            net::PushResult::kComplete);
  net::RobotHeadingMsg h;
  ASSERT_EQ(net::deserialize(out.payload, h), net::RobotHeadingResult::kOk);
  EXPECT_FLOAT_EQ(h.heading, 0.5F);
}

}  // namespace
}  // namespace twinsight::sim

#include "twinsight/sim/live.hpp"

namespace twinsight::sim {
namespace {

TEST(LiveSim, RendersFramesAndSendsBroadcasts) {
  boost::asio::io_context io;
  boost::asio::ip::udp::socket rx(
      io, boost::asio::ip::udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  LiveSimConfig c;
  c.scenario = "crossing";
  c.heading_port = rx.local_endpoint().port();
  c.paced = false;
  c.width_px = 320;
  c.height_px = 180;
  LiveSim live(c);
  Frame f;
  TimeNs prev = 0;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(live.read(f).is_ok());
    EXPECT_EQ(f.seq, static_cast<std::uint64_t>(i));
    EXPECT_EQ(f.bgr.cols, 320);
    EXPECT_GT(f.stamp_ns, prev);
    prev = f.stamp_ns;
  }
  EXPECT_GT(live.sender_counters().sent, 5U);
  EXPECT_LT(rx.available(), 100000U);
  EXPECT_GT(rx.available(), 0U);
  EXPECT_THROW(LiveSim(LiveSimConfig{"no_such_scenario"}), std::runtime_error);
}

TEST(LiveSim, ALateReaderMissesFramesAndTheStampsKeepRealTime) {
  // Paced: a reader 300 ms late (ten frame periods at 30 fps) gets the frame due now, not
  // the next one in line; the missed ones leave a gap in the sequence numbers.
  LiveSimConfig c;
  c.scenario = "crossing";
  c.heading_address = "";  // no broadcasts needed
  c.width_px = 160;
  c.height_px = 90;
  LiveSim live(c);
  Frame f;
  ASSERT_TRUE(live.read(f).is_ok());
  ASSERT_TRUE(live.read(f).is_ok());
  const std::uint64_t seq_before = f.seq;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const TimeNs late_ns = monotonic_now();
  ASSERT_TRUE(live.read(f).is_ok());
  const TimeNs period_ns = from_seconds(1.0 / live.scenario().fps);
  // The returned frame's instant is at most one period before the read began...
  EXPECT_GT(f.stamp_ns, late_ns - period_ns);
  // ...so at least (300 ms - one period) / period frames were skipped.
  const auto min_skipped = static_cast<std::uint64_t>((from_seconds(0.3) - period_ns) / period_ns);
  EXPECT_GE(live.frames_skipped(), min_skipped);
  EXPECT_EQ(f.seq, seq_before + 1 + live.frames_skipped());
  EXPECT_EQ(live.last().index, static_cast<int>(f.seq));  // the world's own frame index
}

}  // namespace
}  // namespace twinsight::sim
