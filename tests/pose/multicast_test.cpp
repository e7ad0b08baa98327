// Sender -> receiver over real multicast on the loopback interface (127.0.0.1), the listen
// tool, and the config parser. See docs/pose_packet.md ("Loopback multicast") for why this
// works here although `lo` lacks the MULTICAST flag.
#include <gtest/gtest.h>

#include <atomic>
#include <boost/asio/buffer.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <future>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "pose/test_util.hpp"
#include "twinsight/config/reader.hpp"
#include "twinsight/pose/listen.hpp"
#include "twinsight/pose/pose_receiver.hpp"
#include "twinsight/pose/pose_sender.hpp"

namespace twinsight::pose {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;

/// Generous guard against a hang; the tests never pass or fail on timing.
constexpr auto kGuard = 20s;

/// Runs an io_context on its own thread (the "network thread") until destroyed.
class NetworkThread {
 public:
  NetworkThread() : work_(asio::make_work_guard(io_)), thread_([this] { io_.run(); }) {}
  ~NetworkThread() { stop(); }
  void stop() {
    work_.reset();
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }
  asio::io_context& io() { return io_; }
  /// Runs f on the network thread and waits for it.
  template <typename F>
  void run_on(F f) {
    std::promise<void> done;
    asio::post(io_, [&] {
      f();
      done.set_value();
    });
    done.get_future().wait();
  }

 private:
  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_;
  std::thread thread_;
};

/// Collects accepted packets (callback on the network thread).
class Inbox {
 public:
  void push(const PosePacket& p) {
    std::lock_guard<std::mutex> lock(mu_);
    packets_.push_back(p);
    cv_.notify_all();
  }
  bool wait_for(std::size_t n) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, kGuard, [&] { return packets_.size() >= n; });
  }
  std::vector<PosePacket> packets() {
    std::lock_guard<std::mutex> lock(mu_);
    return packets_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<PosePacket> packets_;
};

PoseOutputConfig loopback_config(int port) {
  PoseOutputConfig c;
  c.enabled = true;
  c.port = port;
  c.interface_address = "127.0.0.1";
  c.loopback = true;
  c.team_id = 5;
  c.observer_id = 3;
  return c;
}

PoseReceiverConfig receiver_config(int port) {
  PoseReceiverConfig c;
  c.port = port;
  c.interface_address = "127.0.0.1";
  return c;
}

/// A receiver on `port` that collects every accepted packet in `inbox` (not yet open).
PoseReceiver inbox_receiver(NetworkThread& net, int port, Inbox& inbox) {
  return PoseReceiver(net.io(), receiver_config(port), test::test_key(),
                      [&inbox](const PosePacket& p, const std::string&) { inbox.push(p); });
}

/// Opens `rx` on the network thread (where its socket lives).
void open_on(NetworkThread& net, PoseReceiver& rx) {
  Status rs;
  net.run_on([&] { rs = rx.open(); });
  ASSERT_TRUE(rs.is_ok()) << rs.message;
}

PosePacket packet_with(int robots) {
  PosePacket p;
  p.stamp_ns = 1'000'000'000;
  p.flags = kObserverHeadingKnown;
  p.observer_field_heading_rad = 1.5F;
  for (int i = 0; i < robots; ++i) {
    RobotPose r;
    r.robot_id = static_cast<std::uint8_t>(i + 1);
    r.state = kVisible | kHeadingIdentified;
    r.x_m = 0.5F * static_cast<float>(i + 1);
    r.confidence = 0.9F;
    p.robots.push_back(r);
  }
  return p;
}

TEST(PoseMulticast, SenderToReceiverOverLoopback) {
  const int port = test::free_udp_port();
  NetworkThread net;
  Inbox inbox;
  PoseReceiver rx = inbox_receiver(net, port, inbox);
  ASSERT_NO_FATAL_FAILURE(open_on(net, rx));
  PoseSender tx(net.io(), loopback_config(port), test::test_key(), /*first_seq=*/100);
  const Status ts = tx.open();
  ASSERT_TRUE(ts.is_ok()) << ts.message;

  constexpr int kPackets = 20;
  for (int i = 0; i < kPackets; ++i) {  // one at a time: no loss from a full socket buffer
    ASSERT_EQ(tx.send(packet_with(i % 4)), SendResult::kQueued);
    ASSERT_TRUE(inbox.wait_for(static_cast<std::size_t>(i + 1))) << "packet " << i;
  }
  const auto got = inbox.packets();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kPackets));
  for (int i = 0; i < kPackets; ++i) {
    PosePacket expected = packet_with(i % 4);
    expected.team_id = 5;
    expected.observer_id = 3;
    expected.seq = 100 + static_cast<std::uint64_t>(i);
    EXPECT_EQ(got[static_cast<std::size_t>(i)], expected) << i;
  }
  const PoseSenderCounters sc = tx.counters();
  EXPECT_EQ(sc.queued, static_cast<std::uint64_t>(kPackets));
  EXPECT_EQ(sc.sent, static_cast<std::uint64_t>(kPackets));
  EXPECT_EQ(sc.send_errors, 0U);
  EXPECT_EQ(tx.next_seq(), 100U + kPackets);
  const PoseReceiverCounters rc = rx.counters();
  EXPECT_EQ(rc.accepted(), static_cast<std::uint64_t>(kPackets));
  EXPECT_EQ(rc.rejected(), 0U);
  net.run_on([&] { rx.close(); });
}

TEST(PoseMulticast, ReceiverRejectsForgedAndReplayedDatagrams) {
  const int port = test::free_udp_port();
  NetworkThread net;
  Inbox inbox;
  PoseReceiver rx = inbox_receiver(net, port, inbox);
  ASSERT_NO_FATAL_FAILURE(open_on(net, rx));

  // A raw socket plays attacker: replays a captured packet, sends one signed with another key,
  // a tampered one and junk.
  asio::io_context io;
  asio::ip::udp::socket raw(io, asio::ip::udp::v4());
  raw.set_option(asio::ip::multicast::outbound_interface(asio::ip::make_address_v4("127.0.0.1")));
  raw.set_option(asio::ip::multicast::enable_loopback(true));
  const asio::ip::udp::endpoint dest(asio::ip::make_address_v4("239.255.43.21"),
                                     static_cast<unsigned short>(port));
  const auto key = test::test_key();
  PosePacket p = packet_with(2);
  p.team_id = 5;
  p.observer_id = 9;
  p.seq = 50;
  std::vector<std::uint8_t> good;
  ASSERT_EQ(encode(p, key.bytes(), good), EncodeResult::kOk);
  std::vector<std::uint8_t> wrong_key(32, 0x5A);
  std::vector<std::uint8_t> forged;
  p.seq = 51;
  ASSERT_EQ(encode(p, wrong_key, forged), EncodeResult::kOk);
  std::vector<std::uint8_t> tampered = good;
  tampered[kHeaderSize + 5] ^= 0x40;
  const std::vector<std::uint8_t> junk(30, 0x11);
  p.seq = 49;  // older, but inside the window
  std::vector<std::uint8_t> older;
  ASSERT_EQ(encode(p, key.bytes(), older), EncodeResult::kOk);

  // A final good packet marks the end: datagrams on one socket arrive in order over loopback.
  p.seq = 60;
  std::vector<std::uint8_t> last;
  ASSERT_EQ(encode(p, key.bytes(), last), EncodeResult::kOk);
  const std::vector<const std::vector<std::uint8_t>*> sequence = {&good, &good,  &forged, &tampered,
                                                                  &junk, &older, &older,  &last};
  for (const auto* d : sequence) {
    raw.send_to(asio::buffer(*d), dest);
  }
  ASSERT_TRUE(inbox.wait_for(3));
  const auto got = inbox.packets();
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got[0].seq, 50U);
  EXPECT_EQ(got[1].seq, 49U);
  EXPECT_EQ(got[2].seq, 60U);
  const PoseReceiverCounters c = rx.counters();
  EXPECT_EQ(c.datagrams, 8U);
  EXPECT_EQ(c.accepted(), 3U);
  EXPECT_EQ(c.count(DecodeResult::kReplayed), 2U);
  EXPECT_EQ(c.count(DecodeResult::kBadMac), 2U);
  EXPECT_EQ(c.count(DecodeResult::kTooShort), 1U);
  EXPECT_EQ(format_counters(c), "accepted=3 rejected=5 (too_short=1 bad_mac=2 replayed=2)");
  net.run_on([&] { rx.close(); });
}

TEST(PoseMulticast, ConcurrentSendersGetUniqueSequenceNumbers) {
  const int port = test::free_udp_port();
  NetworkThread net;
  std::mutex mu;
  std::set<std::uint64_t> seen;
  std::atomic<int> duplicates{0};
  PoseReceiver rx(net.io(), receiver_config(port), test::test_key(),
                  [&](const PosePacket& p, const std::string&) {
                    std::lock_guard<std::mutex> lock(mu);
                    if (!seen.insert(p.seq).second) ++duplicates;
                  });
  ASSERT_NO_FATAL_FAILURE(open_on(net, rx));
  PoseSender tx(net.io(), loopback_config(port), test::test_key(), 1);
  ASSERT_TRUE(tx.open().is_ok());
  constexpr int kThreads = 4;
  constexpr int kEach = 50;
  std::atomic<int> queued{0};
  std::atomic<int> full{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < kEach; ++i) {
        const SendResult r = tx.send(packet_with(1));
        if (r == SendResult::kQueued) ++queued;
        if (r == SendResult::kQueueFull) ++full;
      }
    });
  }
  for (auto& t : threads) t.join();
  // Wait until every posted datagram completed (normally after the first round trip).
  for (int i = 0; i < 20000; ++i) {
    net.run_on([] {});
    const PoseSenderCounters c = tx.counters();
    if (c.sent + c.send_errors == c.queued) break;
    std::this_thread::sleep_for(1ms);
  }
  const PoseSenderCounters c = tx.counters();
  EXPECT_EQ(queued + full, kThreads * kEach);
  EXPECT_EQ(c.queued, static_cast<std::uint64_t>(queued.load()));
  EXPECT_EQ(c.dropped, static_cast<std::uint64_t>(full.load()));
  EXPECT_EQ(c.sent + c.send_errors, c.queued);
  EXPECT_EQ(tx.next_seq(), 1U + static_cast<std::uint64_t>(queued.load()));
  net.run_on([&] { rx.close(); });
  net.stop();
  EXPECT_EQ(duplicates.load(), 0);
  for (std::uint64_t s : seen) {
    EXPECT_GE(s, 1U);
    EXPECT_LE(s, static_cast<std::uint64_t>(queued.load()));
  }
}

TEST(PoseSender, SendBeforeOpenAndOversizedPacketsAreCountedNotThrown) {
  asio::io_context io;  // not running
  PoseSender tx(io, loopback_config(test::free_udp_port()), test::test_key(), 1);
  EXPECT_EQ(tx.send(packet_with(1)), SendResult::kNotOpen);
  ASSERT_TRUE(tx.open().is_ok());
  EXPECT_EQ(tx.send(packet_with(static_cast<int>(kMaxRobots) + 1)), SendResult::kEncodeError);
  EXPECT_EQ(tx.next_seq(), 1U);  // no number used up
  for (std::uint64_t i = 0; i < PoseSender::kMaxPending; ++i) {
    EXPECT_EQ(tx.send(packet_with(0)), SendResult::kQueued);
  }
  EXPECT_EQ(tx.send(packet_with(0)), SendResult::kQueueFull);
  const PoseSenderCounters c = tx.counters();
  EXPECT_EQ(c.queued, PoseSender::kMaxPending);
  EXPECT_EQ(c.dropped, 2U);
  EXPECT_EQ(c.encode_errors, 1U);
  EXPECT_EQ(c.sent, 0U);
  io.run();  // the queued datagrams go out now
  EXPECT_EQ(tx.counters().sent + tx.counters().send_errors, PoseSender::kMaxPending);
}

TEST(PoseSender, OpenErrorsNameTheSetting) {
  asio::io_context io;
  PoseOutputConfig c = loopback_config(17010);
  c.group = "10.1.2.3";
  Status s = PoseSender(io, c, test::test_key()).open();
  EXPECT_EQ(s.code, StatusCode::kInvalidInput);
  EXPECT_NE(s.message.find("pose_output.group: '10.1.2.3'"), std::string::npos) << s.message;

  c = loopback_config(17010);
  c.interface_address = "not-an-address";
  s = PoseSender(io, c, test::test_key()).open();
  EXPECT_NE(s.message.find("interface_address"), std::string::npos) << s.message;

  c = loopback_config(17010);
  c.interface_address = "192.0.2.77";  // TEST-NET: not an address of this machine
  s = PoseSender(io, c, test::test_key()).open();
  EXPECT_EQ(s.code, StatusCode::kIoError);
  EXPECT_NE(s.message.find("192.0.2.77"), std::string::npos) << s.message;

  s = PoseSender(io, loopback_config(17010), TeamKey(std::vector<std::uint8_t>(8, 1))).open();
  EXPECT_NE(s.message.find("8 bytes"), std::string::npos) << s.message;
}

TEST(PoseReceiver, OpenErrorsNameTheSetting) {
  asio::io_context io;
  PoseReceiverConfig c = receiver_config(17010);
  c.group = "127.0.0.1";
  PoseReceiver a(io, c, test::test_key(), nullptr);
  Status s = a.open();
  EXPECT_NE(s.message.find("'127.0.0.1' is not an IPv4 multicast address"), std::string::npos)
      << s.message;
  c = receiver_config(test::free_udp_port());
  c.interface_address = "192.0.2.77";
  PoseReceiver b(io, c, test::test_key(), nullptr);
  s = b.open();
  EXPECT_EQ(s.code, StatusCode::kIoError);
  EXPECT_NE(s.message.find("cannot join"), std::string::npos) << s.message;
}

std::string config_error(const std::string& yaml) {
  try {
    (void)parse_pose_output_config(config::Map::load_string(yaml, "t.yaml"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PoseOutputConfig, DefaultsAndFullParse) {
  const PoseOutputConfig d = parse_pose_output_config(config::Map::load_string("{}", "t.yaml"));
  EXPECT_FALSE(d.enabled);
  EXPECT_EQ(d.group, "239.255.43.21");
  EXPECT_EQ(d.port, 17010);
  EXPECT_EQ(d.ttl, 1);
  EXPECT_EQ(d.interface_address, "127.0.0.1");
  EXPECT_TRUE(d.loopback);
  const PoseOutputConfig c = parse_pose_output_config(config::Map::load_string(
      "{enabled: true, group: 239.1.2.3, port: 4000, ttl: 3, interface_address: '', "
      "loopback: false, key_file: /k, team_id: 12, observer_id: 4}",
      "t.yaml"));
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.group, "239.1.2.3");
  EXPECT_EQ(c.port, 4000);
  EXPECT_EQ(c.ttl, 3);
  EXPECT_EQ(c.interface_address, "");
  EXPECT_FALSE(c.loopback);
  EXPECT_EQ(c.key_file, "/k");
  EXPECT_EQ(c.team_id, 12);
  EXPECT_EQ(c.observer_id, 4);
}

TEST(PoseOutputConfig, BadValuesNameFileKeyAndValue) {
  EXPECT_NE(config_error("{group: 10.0.0.1}").find("t.yaml: group: got '10.0.0.1'"),
            std::string::npos)
      << config_error("{group: 10.0.0.1}");
  EXPECT_NE(config_error("{interface_address: eth0}").find("interface_address"), std::string::npos);
  EXPECT_NE(config_error("{port: 0}").find("port"), std::string::npos);
  EXPECT_NE(config_error("{ttl: 256}").find("ttl"), std::string::npos);
  EXPECT_NE(config_error("{team_id: 70000}").find("team_id"), std::string::npos);
  EXPECT_NE(config_error("{enabled: true, key_file: ''}").find("key_file"), std::string::npos);
  EXPECT_NE(config_error("{grup: 239.1.1.1}").find("grup"), std::string::npos);
}

// ---- the listen tool ---------------------------------------------------------------------------

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

TEST(Listen, PrintsPacketsAndCountsThenExits) {
  test::TempDir dir;
  const std::string key_path = dir.file("team.key");
  ASSERT_TRUE(test::write_file(key_path, test::kTestKeyHex, 0600));
  const int port = test::free_udp_port();
  ListenOptions o;
  o.key_file = key_path;
  o.port = port;
  o.count = 3;
  o.timeout_s = 20;  // guard only
  o.json = true;

  NetworkThread net;
  PoseSender tx(net.io(), loopback_config(port), test::test_key(), 7);
  ASSERT_TRUE(tx.open().is_ok());
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  ASSERT_NE(out, nullptr);
  ASSERT_NE(err, nullptr);
  int rc = -1;
  std::atomic<bool> ready{false};
  std::thread listener([&] { rc = run_listen(o, out, err, false, [&] { ready = true; }); });
  while (!ready) std::this_thread::sleep_for(1ms);
  // Keep sending until the listener has had its three (it may drop none, but be robust).
  std::atomic<bool> done{false};
  std::thread sender([&] {
    for (int i = 0; i < 2000 && !done; ++i) {
      (void)tx.send(packet_with(2));
      std::this_thread::sleep_for(5ms);
    }
  });
  listener.join();
  done = true;
  sender.join();
  EXPECT_EQ(rc, 0);
  const std::string text = read_all(out);
  const std::string errors = read_all(err);
  std::fclose(out);
  std::fclose(err);
  int lines = 0;
  for (char ch : text) lines += ch == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 3) << text;
  EXPECT_NE(text.find("{\"version\":2,\"team_id\":5,\"observer_id\":3,"), std::string::npos)
      << text;
  EXPECT_NE(text.find("\"seq\":7,"), std::string::npos) << text;
  EXPECT_NE(errors.find("listen: accepted=3 rejected=0"), std::string::npos) << errors;
}

TEST(Listen, TimeoutWithoutPacketsExitsZero) {
  test::TempDir dir;
  const std::string key_path = dir.file("team.key");
  ASSERT_TRUE(test::write_file(key_path, test::kTestKeyHex, 0600));
  ListenOptions o;
  o.key_file = key_path;
  o.port = test::free_udp_port();
  o.timeout_s = 0.05;
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  EXPECT_EQ(run_listen(o, out, err), 0);
  EXPECT_EQ(read_all(out), "");
  EXPECT_NE(read_all(err).find("accepted=0"), std::string::npos);
  std::fclose(out);
  std::fclose(err);
}

TEST(Listen, RefusesAnOpenKeyFile) {
  test::TempDir dir;
  const std::string key_path = dir.file("team.key");
  ASSERT_TRUE(test::write_file(key_path, test::kTestKeyHex, 0644));
  ListenOptions o;
  o.key_file = key_path;
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  EXPECT_EQ(run_listen(o, out, err), 1);
  EXPECT_NE(read_all(err).find("has mode 0644"), std::string::npos);
  std::fclose(out);
  std::fclose(err);
}

}  // namespace
}  // namespace twinsight::pose
