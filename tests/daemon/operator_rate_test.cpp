// The bar of the operator's status line: against NimbRo-format senders on loopback (real UDP,
// the project's NimbroSender, real RobotHeading datagrams), the status line shows each
// robot's heading rate within 1 Hz of the true rate. Arrival stamps come from the receiver's
// clock: an injected one the test sets per datagram (exact schedules with seeded jitter), or
// the real monotonic clock with the true rate taken from the measured send stamps. The waits
// are hang guards only.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <regex>
#include <thread>
#include <vector>

#include "net/udp_test_util.hpp"
#include "twinsight/daemon/status.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/nimbro_packet.hpp"
#include "twinsight/net/nimbro_sender.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::daemon {
namespace {

namespace asio = boost::asio;
using net::testing::NetworkThread;
using net::testing::wait_for;

/// The rates the status line prints: "headings[1=10.0Hz,12ms 2=25.0Hz,3ms]" -> {1: 10, 2: 25}.
std::map<int, double> rates_in(const std::string& line) {
  std::map<int, double> out;
  const std::regex re(R"((\d+)=([0-9.]+)Hz,)");
  for (auto it = std::sregex_iterator(line.begin(), line.end(), re); it != std::sregex_iterator();
       ++it) {
    out[std::stoi((*it)[1])] = std::stod((*it)[2]);
  }
  return out;
}

std::string status_line_of(const net::HeadingReceiver& rx, TimeNs now_ns) {
  StatusSample s;
  s.source = "test";
  s.capture_state = "streaming";
  s.period_s = 1.0;
  s.heading_streams = rx.streams(now_ns, 500.0);
  return format_status(s);
}

struct Send {
  TimeNs at_ns;
  int robot;  ///< Index into the senders.
};

/// One robot's sends at rate_hz from t0 for `seconds`, each +-jitter_ms (uniform, seeded).
std::vector<Send> schedule(int robot, double rate_hz, double seconds, double jitter_ms,
                           std::mt19937& rng) {
  std::uniform_real_distribution<double> j(-jitter_ms, jitter_ms);
  std::vector<Send> out;
  const int n = static_cast<int>(std::lround(rate_hz * seconds));
  for (int i = 0; i < n; ++i) {
    out.push_back({from_seconds(10.0 + i / rate_hz + j(rng) * 1e-3), robot});
  }
  return out;
}

class OperatorRate : public ::testing::Test {
 protected:
  OperatorRate() : robot1_(sender_io_, "127.0.0.1", 0), robot2_(sender_io_, "127.0.0.1", 0) {}

  net::HeadingReceiverConfig config() {
    net::HeadingReceiverConfig cfg;  // rate_window_ms: the default 2000
    cfg.bind_address = "127.0.0.1";
    cfg.port = 0;
    cfg.robots = {{1, "127.0.0.1", robot1_.local_endpoint().port()},
                  {2, "127.0.0.1", robot2_.local_endpoint().port()}};
    return cfg;
  }
  /// Sends one RobotHeading datagram from robot `i` (0 or 1).
  void send(int i, std::uint16_t n, const asio::ip::udp::endpoint& to) {
    net::RobotHeadingMsg h;
    h.stamp_sec = 100 + n;
    h.heading = 0.25F * static_cast<float>(i);
    net::NimbroSender& s = i == 0 ? robot1_ : robot2_;
    ASSERT_TRUE(s.send(net::encode_message(net::make_robot_heading_message(h, n, n)), to).is_ok());
  }

  asio::io_context sender_io_;
  net::NimbroSender robot1_, robot2_;
};

TEST_F(OperatorRate, ExplicitStampsTenAndTwentyFiveHzReadWithinOneHz) {
  NetworkThread net;
  std::atomic<TimeNs> clock{0};
  net::HeadingReceiver rx(net.io(), config(), [&clock] { return clock.load(); });
  rx.start();
  net.start();
  std::mt19937 rng(21);
  std::vector<Send> all = schedule(0, 10.0, 8.0, 3.0, rng);
  const std::vector<Send> fast = schedule(1, 25.0, 8.0, 3.0, rng);
  all.insert(all.end(), fast.begin(), fast.end());
  std::sort(all.begin(), all.end(), [](const Send& a, const Send& b) { return a.at_ns < b.at_ns; });
  std::uint64_t sent = 0;
  std::uint16_t n = 0;
  int checked = 0;
  TimeNs next_check = from_seconds(12.5);  // once the 2 s window lies inside the run
  for (const Send& s : all) {
    if (s.at_ns >= next_check) {
      const std::string line = status_line_of(rx, next_check);
      const std::map<int, double> r = rates_in(line);
      ASSERT_EQ(r.size(), 2U) << line;
      EXPECT_NEAR(r.at(1), 10.0, 1.0) << line;
      EXPECT_NEAR(r.at(2), 25.0, 1.0) << line;
      ++checked;
      next_check += from_seconds(0.5);
    }
    clock = s.at_ns;
    send(s.robot, ++n, rx.local_endpoint());
    ++sent;
    ASSERT_TRUE(wait_for([&] { return rx.counters().headings >= sent; }));
  }
  EXPECT_EQ(checked, 11);  // 12.5 s .. 17.5 s
  std::printf("%s\n", status_line_of(rx, all.back().at_ns).c_str());
  rx.stop();
  net.finish();
}

// Real time: the senders pace themselves at 10 and 25 Hz on the monotonic clock and note each
// send; the true rate is the count of those notes in the receiver's 2 s window, and the
// status line must be within 1 Hz of it.
TEST_F(OperatorRate, PacedSendersReadWithinOneHzOfTheirMeasuredRate) {
  NetworkThread net;
  net::HeadingReceiver rx(net.io(), config());
  rx.start();
  net.start();
  const auto to = rx.local_endpoint();
  std::vector<TimeNs> stamps[2];
  const double rates[2] = {10.0, 25.0};
  const TimeNs t0 = monotonic_now();
  TimeNs next[2] = {t0, t0};
  std::uint16_t n = 0;
  while (std::min(next[0], next[1]) < t0 + from_seconds(3.0)) {
    const int i = next[0] <= next[1] ? 0 : 1;
    std::this_thread::sleep_for(
        std::chrono::nanoseconds(std::max<TimeNs>(0, next[i] - monotonic_now())));
    stamps[i].push_back(monotonic_now());
    send(i, ++n, to);
    next[i] += from_seconds(1.0 / rates[i]);
  }
  const std::uint64_t total = stamps[0].size() + stamps[1].size();
  ASSERT_TRUE(wait_for([&] { return rx.counters().headings >= total; }));
  const TimeNs now = monotonic_now();
  const std::string line = status_line_of(rx, now);
  const std::map<int, double> r = rates_in(line);
  ASSERT_EQ(r.size(), 2U) << line;
  for (int i = 0; i < 2; ++i) {
    const TimeNs from = now - from_seconds(2.0);
    const auto in_window =
        std::count_if(stamps[i].begin(), stamps[i].end(), [&](TimeNs t) { return t > from; });
    const double true_hz = static_cast<double>(in_window) / 2.0;
    EXPECT_NEAR(r.at(i + 1), true_hz, 1.0)
        << line << " robot " << i + 1 << " sent " << in_window << " in the window";
  }
  std::printf("%s\n", line.c_str());
  rx.stop();
  net.finish();
}

}  // namespace
}  // namespace twinsight::daemon
