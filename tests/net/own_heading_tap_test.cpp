// The observer's own heading: the heading receiver hands every valid heading of the
// configured own robot id to its tap (network thread), which feeds the ObserverStore; the
// other robots' headings do not reach it.
#include <gtest/gtest.h>

#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <chrono>
#include <thread>

#include "net/fixtures.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/observer_state.hpp"

namespace twinsight::net {
namespace {

namespace asio = boost::asio;

TEST(OwnHeadingTap, OnlyTheOwnRobotsHeadingsReachTheObserverStore) {
  asio::io_context io;
  auto guard = asio::make_work_guard(io);
  asio::io_context send_io;
  NimbroSender own(send_io, "127.0.0.1", 0);
  NimbroSender mate(send_io, "127.0.0.1", 0);
  HeadingReceiverConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.port = 0;
  cfg.robots = {{4, "127.0.0.1", own.local_endpoint().port()},
                {2, "127.0.0.1", mate.local_endpoint().port()}};
  HeadingReceiver rx(io, cfg);
  ObserverStore store;
  std::atomic<int> tapped{0};
  rx.set_heading_tap(4, [&](const HeadingUpdate& u) {
    EXPECT_EQ(u.robot_id, 4);
    ObserverValues v;
    v.heading_rad = u.heading_rad;
    (void)store.add(ObserverInput::kHeading, u.recv_ns, u.sender_stamp_ns, v);
    ++tapped;
  });
  rx.start();
  std::thread net([&] { io.run(); });
  const auto dgs = testing::fixture_datagrams("robot_heading_plain");
  for (std::size_t i = 0; i < 10; ++i) {
    ASSERT_TRUE(own.send({dgs[i]}, rx.local_endpoint()).is_ok());
    ASSERT_TRUE(mate.send({dgs[i + 20]}, rx.local_endpoint()).is_ok());
  }
  for (int i = 0; i < 2000 && rx.counters().headings < 20; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // hang guard only
  }
  guard.reset();
  rx.stop();
  net.join();
  EXPECT_EQ(rx.counters().headings, 20U);
  EXPECT_EQ(tapped.load(), 10);
  const ObserverStoreCounters c = store.counters();
  EXPECT_EQ(c.of(ObserverInput::kHeading).added, 10U);
  EXPECT_EQ(c.of(ObserverInput::kHeading).rejected, 0U);
  EXPECT_NE(store.sample_at(c.of(ObserverInput::kHeading).last_recv_ns).of(ObserverInput::kHeading),
            InputStatus::kMissing);
}

}  // namespace
}  // namespace twinsight::net
