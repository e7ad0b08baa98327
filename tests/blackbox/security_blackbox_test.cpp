// Issue 7 security, black-box: forged and replayed pose packets are rejected by
// `twinsight listen`; a spoofed heading stream from an unconfigured sender is counted and
// dropped by twinsightd and changes no identity. Real processes, real UDP over loopback.
// Times are only generous hang guards.
#include <gtest/gtest.h>

#include <boost/asio/buffer.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/udp.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "blackbox/dir_fixture.hpp"
#include "blackbox/proc.hpp"
#include "twinsight/pose/key.hpp"
#include "twinsight/pose/pose_wire.hpp"

namespace twinsight::blackbox {
namespace {
namespace fs = std::filesystem;
namespace asio = boost::asio;

class SecurityBlackbox : public DirFixture {
 protected:
  SecurityBlackbox() : DirFixture("twinsight_sec_") {}
};

/// Replaces the one occurrence of `from` in `s` (the test fails when it is not exactly one).
void replace_once(std::string& s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  ASSERT_EQ(s.find(from, at + 1), std::string::npos) << from;
  s.replace(at, from.size(), to);
}

TEST_F(SecurityBlackbox, ForgedAndReplayedPosePacketsAreRejectedByListen) {
  const std::string key = key_file();
  const int port = test_port(24000, 0);
  const std::string cfg = write(
      "pose.yaml",
      "source:\n  uri: \"gst:videotestsrc is-live=true ! video/x-raw,width=320,height=240,"
      "framerate=30/1 ! videoconvert ! appsink max-buffers=2 drop=true\"\n"
      "pose_output:\n  enabled: true\n  team_id: 4\n  observer_id: 2\n  port: " +
          std::to_string(port) + "\n  key_file: " + key + "\n");
  Proc listen({TWINSIGHT_CLI_PATH, "listen", "--key", key, "--port", std::to_string(port),
               "--timeout-s", "120"});
  // The attacker: hears the group like any member, without the key.
  asio::io_context io;
  asio::ip::udp::socket tap(io);
  tap.open(asio::ip::udp::v4());
  tap.set_option(asio::ip::udp::socket::reuse_address(true));
  tap.bind({asio::ip::address_v4::any(), static_cast<unsigned short>(port)});
  const auto group = asio::ip::make_address_v4("239.255.43.21");
  const auto lo = asio::ip::make_address_v4("127.0.0.1");
  tap.set_option(asio::ip::multicast::join_group(group, lo));
  tap.set_option(asio::ip::multicast::outbound_interface(lo));
  tap.set_option(asio::ip::multicast::enable_loopback(true));

  Proc d({TWINSIGHTD_PATH, "--config", cfg});
  ASSERT_NE(d.wait_for("pose output to", 30), std::string::npos) << d.output();
  // Once the listener has accepted packets, capture one more that it accepts too.
  ASSERT_NE(listen.wait_for("team=4 observer=2 seq=", 60), std::string::npos) << listen.output();
  std::vector<std::uint8_t> captured(2048);
  pollfd pfd{tap.native_handle(), POLLIN, 0};
  while (::poll(&pfd, 1, 0) == 1) (void)tap.receive(asio::buffer(captured));  // older ones
  ASSERT_EQ(::poll(&pfd, 1, 30000), 1) << "no pose packet on the group";  // hang guard
  const std::size_t n = tap.receive(asio::buffer(captured));
  captured.resize(n);
  const pose::TeamKey team_key = pose::load_team_key(key);
  pose::PosePacket seen;
  ASSERT_EQ(pose::decode(captured.data(), captured.size(), team_key.data(), team_key.size(), seen),
            pose::DecodeResult::kOk);
  ASSERT_NE(listen.wait_for("seq=" + std::to_string(seen.seq), 30), std::string::npos)
      << "the listener never accepted the captured packet\n" << listen.output();
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait_exit(15), 0) << d.output();

  const asio::ip::udp::endpoint to(group, static_cast<unsigned short>(port));
  // 1. Replay: the captured packet, byte for byte (a valid MAC, an old sequence number).
  tap.send_to(asio::buffer(captured), to);
  // 2. Forgery: the captured packet with another sequence number, MAC left as it was.
  std::vector<std::uint8_t> forged = captured;
  forged[16] ^= 0x01;  // the header's seq field, bytes 16..23 (docs/pose_packet.md); MAC kept
  tap.send_to(asio::buffer(forged), to);
  // 3. Forgery: a well-formed packet signed with a key that is not the team's.
  pose::PosePacket fake = seen;
  fake.seq = seen.seq + 1000;
  std::vector<std::uint8_t> wrong_key(32, 0x5A), signed_wrong;
  ASSERT_EQ(pose::encode(fake, wrong_key, signed_wrong), pose::EncodeResult::kOk);
  tap.send_to(asio::buffer(signed_wrong), to);
  // 4. A genuine packet (team key, fresh number) marks the end: loopback keeps the order.
  fake.seq = seen.seq + 2000;
  std::vector<std::uint8_t> genuine;
  ASSERT_EQ(pose::encode(fake, team_key.bytes(), genuine), pose::EncodeResult::kOk);
  tap.send_to(asio::buffer(genuine), to);
  ASSERT_NE(listen.wait_for("seq=" + std::to_string(fake.seq), 30), std::string::npos)
      << listen.output();
  listen.signal(SIGTERM);
  EXPECT_EQ(listen.wait_exit(15), 0) << listen.output();
  const std::size_t summary = listen.output().find("listen: accepted=");
  ASSERT_NE(summary, std::string::npos) << listen.output();
  const std::string counts = listen.output().substr(summary);
  std::printf("%s", counts.c_str());
  EXPECT_NE(counts.find("rejected=3 (bad_mac=2 replayed=1)"), std::string::npos) << counts;
  // Neither forgery was printed as a packet.
  EXPECT_EQ(listen.output().find("seq=" + std::to_string(seen.seq + 1000)), std::string::npos);
}

TEST_F(SecurityBlackbox, SpoofedHeadingsFromAnUnknownSenderChangeNoIdentity) {
  // The embedded default (sim:crossing, three robots broadcasting over loopback) on ports of
  // its own, pose output on, status every 0.5 s.
  std::ifstream in(std::string(TWINSIGHT_SOURCE_DIR) + "/config/twinsight.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string cfg = ss.str();
  const std::string key = key_file();
  const int heading_port = test_port(24000, 1);
  const int first_robot = test_port(24000, 2);  // robots send from here .. + 2
  const int pose_port = test_port(24000, 5);
  const auto str = [](int v) { return std::to_string(v); };
  replace_once(cfg, "heading_port: 17001", "heading_port: " + str(heading_port));
  replace_once(cfg, "first_source_port: 17101", "first_source_port: " + str(first_robot));
  replace_once(cfg, "  port: 17001 ", "  port: " + str(heading_port) + " ");
  replace_once(cfg, "port: 17101}", "port: " + str(first_robot) + "}");
  replace_once(cfg, "port: 17102}", "port: " + str(first_robot + 1) + "}");
  replace_once(cfg, "port: 17103}", "port: " + str(first_robot + 2) + "}");
  replace_once(cfg, "  enabled: false              # true needs key_file",
               "  enabled: true               # true needs key_file");
  replace_once(cfg, "  port: 17010 ", "  port: " + str(pose_port) + " ");
  replace_once(cfg, "key_file: /etc/twinsight/team.key", "key_file: " + key);
  replace_once(cfg, "status_period_s: 5 ", "status_period_s: 0.5 ");
  const std::string path = write("sim.yaml", cfg);

  Proc listen({TWINSIGHT_CLI_PATH, "listen", "--key", key, "--port", str(pose_port),
               "--timeout-s", "300"});
  Proc d({TWINSIGHTD_PATH, "--config", path});
  ASSERT_NE(d.wait_for("pose output to", 60), std::string::npos) << d.output();
  // Reads both outputs (neither child may block on a full pipe) until the listener has
  // printed each robot id at or after `from`.
  const auto all_identified = [&](std::size_t from, double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < deadline) {
      bool all = true;
      for (const char* id : {"robot=1 ", "robot=2 ", "robot=3 "}) {
        all = all && listen.output().find(id, from) != std::string::npos;
      }
      if (all) return true;
      listen.pump(0.2);
      d.pump(0.01);
    }
    return false;
  };
  const auto tail = [](const std::string& t) {
    return t.size() > 3000 ? t.substr(t.size() - 3000) : t;
  };
  ASSERT_TRUE(all_identified(0, 240))
      << "the team was never identified\nlistener (tail):\n" << tail(listen.output())
      << "\ndaemon (tail):\n" << tail(d.output());
  // The spoof: 3000 valid NimbRo RobotHeading datagrams (heading 3.0 rad, the sender's clock
  // an hour off) from 127.0.0.1 on a port no robot is configured with.
  Proc spoof({TWINSIGHT_CLI_PATH, "flood", "--port", str(heading_port), "--rate-hz", "1000",
              "--count", "3000", "--duration-s", "60", "--heading-rad", "3.0",
              "--stamp-offset-s", "3600"});
  int spoof_rc = -1;
  for (int i = 0; i < 900 && spoof_rc == -1; ++i) {
    spoof_rc = spoof.wait_exit(0.05);
    listen.pump(0.05);
    d.pump(0.01);
  }
  ASSERT_EQ(spoof_rc, 0) << spoof.output();
  ASSERT_NE(spoof.output().find("flood: sent=3000 errors=0"), std::string::npos)
      << spoof.output();
  // Every robot is identified again after the spoof, by its own broadcasts.
  listen.pump(0.2);
  const std::size_t after = listen.output().size();
  EXPECT_TRUE(all_identified(after, 60)) << listen.output().substr(after, 4000);
  // The daemon counted the spoofed datagrams as unknown senders (all of them that the kernel
  // delivered) and nothing else as unknown: the robots' own streams stay accepted.
  const std::size_t mark = d.output().size();
  std::string line;
  for (int i = 0; i < 200 && line.empty(); ++i) {
    d.pump(0.25);
    listen.pump(0.01);
    const auto lines = status_lines(d.output(), mark);
    if (!lines.empty()) line = lines.back();
  }
  ASSERT_FALSE(line.empty()) << d.output();
  const double unknown = field(line, "unknown_sender=");
  std::printf("spoofed 3000, daemon counted unknown_sender=%.0f: %s\n", unknown, line.c_str());
  EXPECT_GT(unknown, 0.0) << line;
  EXPECT_LE(unknown, 3000.0) << line;
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(30), 0) << d.output();
  listen.signal(SIGTERM);
  EXPECT_EQ(listen.wait_exit(15), 0);
}

}  // namespace
}  // namespace twinsight::blackbox
