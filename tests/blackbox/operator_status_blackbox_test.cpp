// What the operator sees, black-box: the real twinsightd's status lines name each robot's
// heading stream (rate, age, stale), count strangers' datagrams apart from malformed ones, end
// with a final status line, and --log-level debug says when streams start and go stale. The
// waits are hang guards only; no figure is compared with the wall clock.
#include <gtest/gtest.h>

#include <string>

#include "blackbox/dir_fixture.hpp"
#include "blackbox/proc.hpp"

namespace twinsight::blackbox {
namespace {

class OperatorStatusBlackbox : public DirFixture {
 protected:
  OperatorStatusBlackbox() : DirFixture("twinsight_opstatus_") {}
};

TEST_F(OperatorStatusBlackbox, StreamsStaleRobotsUnknownSendersAndTheFinalLine) {
  const int heading_port = test_port(28000, 0);
  const int robot_port = test_port(28000, 1);
  const std::string cfg = write(
      "ops.yaml",
      "source:\n"
      "  uri: \"gst:videotestsrc is-live=true ! video/x-raw,width=320,height=240,"
      "framerate=30/1 ! videoconvert ! appsink max-buffers=2 drop=true\"\n"
      "logging:\n  status_period_s: 0.2\n"
      "heading_store:\n  stale_after_ms: 500\n"
      "heading_receiver:\n  bind_address: 127.0.0.1\n  port: " +
          std::to_string(heading_port) +
          "\n  robots:\n    - {id: 1, address: 127.0.0.1, port: " + std::to_string(robot_port) +
          "}\n    - {id: 2, address: 127.0.0.1, port: " + std::to_string(robot_port + 1) + "}\n");
  Proc d({TWINSIGHTD_PATH, "--config", cfg, "--log-level", "debug"});
  ASSERT_NE(d.wait_for("state=streaming", 30), std::string::npos) << d.output();
  EXPECT_NE(d.wait_for("headings[1=never 2=never] stale=[1(never) 2(never)]", 30),
            std::string::npos)
      << d.output();
  // Robot 1: 300 headings at 100 Hz; a stranger: 10 datagrams.
  Proc robot({TWINSIGHT_CLI_PATH, "flood", "--port", std::to_string(heading_port), "--from-port",
              std::to_string(robot_port), "--rate-hz", "100", "--count", "300", "--duration-s",
              "30"});
  Proc stranger({TWINSIGHT_CLI_PATH, "flood", "--port", std::to_string(heading_port), "--rate-hz",
                 "100", "--count", "10", "--duration-s", "30"});
  EXPECT_EQ(robot.wait_exit(60), 0) << robot.output();
  EXPECT_EQ(stranger.wait_exit(60), 0) << stranger.output();
  EXPECT_NE(d.wait_for("robot 1: first datagram, from 127.0.0.1:" + std::to_string(robot_port), 30),
            std::string::npos)
      << d.output();
  EXPECT_NE(d.wait_for("heading stream of robot 1 started", 30), std::string::npos) << d.output();
  // Once robot 1 has been quiet for 500 ms, it is named stale too.
  const std::size_t stale = d.wait_for("heading stream of robot 1 is stale", 30);
  ASSERT_NE(stale, std::string::npos) << d.output();
  const std::size_t line = d.wait_for("stale=[1 2(never)]", 30);
  ASSERT_NE(line, std::string::npos) << d.output();
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(15), 0) << d.output();
  const std::size_t final_at = d.output().find("final status (");
  ASSERT_NE(final_at, std::string::npos) << d.output();
  const std::string final_line =
      d.output().substr(final_at, d.output().find('\n', final_at) - final_at);
  // Whole run: 310 heading datagrams in, none malformed, the stranger's 10 counted apart.
  EXPECT_NE(final_line.find("packets in/out/bad/unknown=310/0/0/10"), std::string::npos)
      << final_line;
  EXPECT_NE(final_line.find("stale=[1 2(never)]"), std::string::npos) << final_line;
  std::printf("%s\n", final_line.c_str());
}

}  // namespace
}  // namespace twinsight::blackbox
