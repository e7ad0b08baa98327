// Issue 7 fault: a robot's clock jumps (+1 h, then -1 h) while it broadcasts. Real UDP over
// loopback into the real receiver, drained into the real store: no crash, each jump counted,
// the stream re-synced (the newest heading is served again right after each jump).
#include <gtest/gtest.h>

#include <boost/asio/executor_work_guard.hpp>
#include <chrono>
#include <cmath>
#include <thread>

#include "net/udp_test_util.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {
namespace {

namespace asio = boost::asio;

using testing::wait_for;  // a hang guard, not a timing check

TEST(SenderClockJump, PlusAndMinusOneHourAreCountedAndResynced) {
  asio::io_context net_io;
  auto guard = asio::make_work_guard(net_io);
  asio::io_context sender_io;
  NimbroSender robot(sender_io, "127.0.0.1", 0);
  HeadingReceiverConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.port = 0;
  cfg.robots = {{7, "127.0.0.1", robot.local_endpoint().port()}};
  HeadingReceiver rx(net_io, cfg);
  rx.start();
  std::thread net_thread([&] { net_io.run(); });

  HeadingStoreConfig store_cfg;  // clock_jump_ms 1000, clock_jump_samples 3
  // Loose bounds: this test is about re-syncing, not about extrapolation limits.
  store_cfg.max_extrapolation_ms = 5000.0;
  store_cfg.max_gap_ms = 5000.0;
  HeadingStore store(store_cfg);
  constexpr TimeNs kHour = 3600LL * 1'000'000'000;
  // Three phases of 12 messages, 5 ms apart: sender clock = local, +1 h, then back (-1 h).
  struct Phase {
    TimeNs offset_ns;
    double heading_rad;
  };
  const Phase phases[] = {{0, 0.5}, {kHour, 1.0}, {0, 1.5}};
  std::uint16_t counter = 0;
  std::uint64_t sent = 0;
  std::vector<std::optional<double>> served;  // the heading served after each phase
  for (const Phase& ph : phases) {
    for (int i = 0; i < 12; ++i) {
      RobotHeadingMsg m;
      const TimeNs stamp = monotonic_now() + ph.offset_ns;
      m.stamp_sec = static_cast<std::uint32_t>(stamp / 1'000'000'000);
      m.stamp_nsec = static_cast<std::uint32_t>(stamp % 1'000'000'000);
      m.heading = static_cast<float>(ph.heading_rad);
      ++counter;
      ASSERT_TRUE(robot
                      .send(encode_message(make_robot_heading_message(m, counter, counter, false)),
                            rx.local_endpoint())
                      .is_ok());
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(wait_for([&] { return rx.counters().headings >= sent; }))
        << rx.counters().headings << " of " << sent;
    rx.drain(store);  // as the pipeline does once per frame
    const std::optional<TimeNs> last = store.last_recv_ns(7);
    ASSERT_TRUE(last.has_value());
    served.push_back(store.heading_at(7, *last));
  }
  guard.reset();
  rx.stop();
  net_thread.join();

  const HeadingStoreCounters& c = store.counters();
  EXPECT_EQ(c.clock_resets, 2U);           // +1 h at once, -1 h after 3 suspect samples
  EXPECT_EQ(c.clock_suspect, 2U);          // held back before the second restart
  EXPECT_EQ(c.added, 36U - 2U);
  ASSERT_EQ(served.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(served[i].has_value()) << "phase " << i << ": stream not re-synced";
    EXPECT_NEAR(*served[i], phases[i].heading_rad, 1e-6) << "phase " << i;
  }
  // The offset estimate follows the sender's clock back to ~0 (within the loopback latency).
  ASSERT_TRUE(store.offset_estimate_ns(7).has_value());
  EXPECT_LT(std::abs(static_cast<double>(*store.offset_estimate_ns(7))), 1e9);
  EXPECT_EQ(rx.counters().unknown_sender, 0U);
}

}  // namespace
}  // namespace twinsight::net
