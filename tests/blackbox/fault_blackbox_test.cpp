// Issue 7 faults, black-box: the real twinsightd with injected faults, observed through its
// status lines and exit code. Times are only generous hang guards (no timing thresholds);
// figures worth reading are printed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "blackbox/dir_fixture.hpp"
#include "blackbox/proc.hpp"

namespace twinsight::blackbox {
namespace {
namespace fs = std::filesystem;

class FaultBlackbox : public DirFixture {
 protected:
  FaultBlackbox() : DirFixture("twinsight_fault_") {}
  /// A live GStreamer test source (cheap to process), status every 0.2 s, plus `extra` YAML.
  static std::string config(const std::string& source_extra, const std::string& extra) {
    return "source:\n"
           "  uri: \"gst:videotestsrc is-live=true ! video/x-raw,width=320,height=240,"
           "framerate=30/1 ! videoconvert ! appsink max-buffers=2 drop=true\"\n" +
           source_extra + "logging:\n  status_period_s: 0.2\n" + extra;
  }
};

TEST_F(FaultBlackbox, CameraVanishesMidStreamAndComesBack) {
  const std::string cfg =
      write("vanish.yaml", config("  reopen_initial_ms: 50\n  reopen_max_ms: 200\n"
                                  "  fault: {vanish_after_frames: 20, vanish_for_ms: 400}\n",
                                  ""));
  Proc d({TWINSIGHTD_PATH, "--config", cfg});
  ASSERT_NE(d.wait_for("ready:", 30), std::string::npos) << d.output();
  const std::size_t gone = d.wait_for("vanished after 20 frames (injected fault", 60);
  ASSERT_NE(gone, std::string::npos) << d.output();
  // Refused while away (400 ms > the 50 ms first backoff), then reopened by itself.
  EXPECT_NE(d.wait_for("not present (injected fault", 30, gone), std::string::npos) << d.output();
  const std::size_t back = d.wait_for("reopened", 30, gone);
  ASSERT_NE(back, std::string::npos) << d.output();
  // Frames flow again: a later full status period streaming with frames processed.
  double fps_after = 0.0;
  std::string line;
  for (int i = 0; i < 100 && fps_after <= 0.0; ++i) {
    d.pump(0.2);
    const auto lines = status_lines(d.output(), back);
    if (lines.size() >= 2 && lines.back().find("state=streaming") != std::string::npos) {
      line = lines.back();
      fps_after = field(line, "fps_out=");
    }
  }
  EXPECT_GT(fps_after, 0.0) << d.output();
  EXPECT_EQ(field(line, "reopens="), 1.0) << line;
  EXPECT_GE(field(line, "src_failures="), 2.0) << line;  // the vanish + >= 1 refused open
  std::printf("after the camera came back: %s\n", line.c_str());
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(15), 0) << d.output();
}

TEST_F(FaultBlackbox, MulticastSendFailuresAreCountedAndFramesKeepFlowing) {
  const std::string key = key_file();
  const int port = test_port(20000, 0);
  const std::string cfg =
      write("sendfail.yaml",
            config("", "pose_output:\n  enabled: true\n  port: " + std::to_string(port) +
                           "\n  key_file: " + key + "\n  fault_fail_every_n_sends: 2\n"));
  Proc listen({TWINSIGHT_CLI_PATH, "listen", "--key", key, "--port", std::to_string(port),
               "--count", "5", "--timeout-s", "60"});
  Proc d({TWINSIGHTD_PATH, "--config", cfg});
  ASSERT_NE(d.wait_for("pose output to", 30), std::string::npos) << d.output();
  // Every 2nd datagram fails in the socket; the others still reach the listener.
  EXPECT_EQ(listen.wait_exit(60), 0) << listen.output();
  EXPECT_NE(listen.output().find("accepted=5"), std::string::npos) << listen.output();
  std::string line;
  for (int i = 0; i < 100; ++i) {
    d.pump(0.2);
    const auto lines = status_lines(d.output());
    if (lines.size() >= 3) {
      line = lines.back();
      if (field(line, "send_errors=") >= 5.0) break;
    }
  }
  EXPECT_GE(field(line, "send_errors="), 5.0) << d.output();
  EXPECT_GT(field(line, "fps_out="), 0.0) << line;
  EXPECT_NE(line.find("state=streaming"), std::string::npos) << line;
  std::printf("with every 2nd send failing: %s\n", line.c_str());
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(15), 0) << d.output();
}

TEST_F(FaultBlackbox, HeadingFloodIsCountedAndSurvived) {
  const int heading_port = test_port(20000, 1);
  const int robot_port = test_port(20000, 2);
  const std::string cfg =
      write("flood.yaml", config("", "heading_receiver:\n  bind_address: 127.0.0.1\n  port: " +
                                         std::to_string(heading_port) +
                                         "\n  robots:\n    - {id: 1, address: 127.0.0.1, port: " +
                                         std::to_string(robot_port) + "}\n"));
  Proc d({TWINSIGHTD_PATH, "--config", cfg});
  ASSERT_NE(d.wait_for("heading receiver on", 30), std::string::npos) << d.output();
  ASSERT_NE(d.wait_for("state=streaming", 30), std::string::npos) << d.output();
  // 2 s at 10,000 datagrams/s from an unknown sender, then 1 s from the configured robot.
  Proc stranger({TWINSIGHT_CLI_PATH, "flood", "--port", std::to_string(heading_port), "--rate-hz",
                 "10000", "--count", "20000", "--duration-s", "30"});
  EXPECT_EQ(stranger.wait_exit(60), 0) << stranger.output();
  EXPECT_NE(stranger.output().find("flood: sent=20000 errors=0"), std::string::npos)
      << stranger.output();
  Proc robot({TWINSIGHT_CLI_PATH, "flood", "--port", std::to_string(heading_port), "--from-port",
              std::to_string(robot_port), "--rate-hz", "10000", "--count", "10000", "--duration-s",
              "30"});
  EXPECT_EQ(robot.wait_exit(60), 0) << robot.output();
  EXPECT_NE(robot.output().find("flood: sent=10000"), std::string::npos) << robot.output();
  d.pump(0.5);  // what the daemon printed during the flood is still in the pipe
  const std::size_t after = d.output().size();
  // Still streaming after the flood: frames come out in a period after the strangers were
  // counted (the first such period; a slow build may have periods without a frame, so no
  // particular period is asked for). Loopback may drop some when the socket buffer
  // overflows: counted as far as they arrived, never more than sent.
  std::string line;
  for (int i = 0; i < 300 && line.empty(); ++i) {  // 60 s hang guard
    d.pump(0.2);
    for (const std::string& l : status_lines(d.output(), after)) {
      if (field(l, "unknown_sender=") > 0.0 && field(l, "fps_out=") > 0.0) {
        line = l;
        break;
      }
    }
  }
  ASSERT_FALSE(line.empty()) << "no frame out after the strangers were counted\n" << d.output();
  EXPECT_NE(line.find("state=streaming"), std::string::npos) << line;
  const double unknown = field(line, "unknown_sender=");
  EXPECT_GT(unknown, 0.0) << line;
  EXPECT_LE(unknown, 20000.0) << line;
  std::printf("after the flood: %s\n", line.c_str());
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(15), 0) << d.output();
}

}  // namespace
}  // namespace twinsight::blackbox
