// Black-box tests of the twinsightd and twinsight executables: spawned as
// child processes, observed through their output, signals and exit codes.
// Times are only generous hang guards; measured figures are printed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "blackbox/proc.hpp"

namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using twinsight::blackbox::Proc;

class Blackbox : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twinsight_bb_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  /// Atomic replace, as an editor or config management would do.
  void replace(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    std::ofstream(tmp) << text;
    fs::rename(tmp, path);
  }
  static std::string live_config(const std::string& extra_logging = "status_period_s: 0.2") {
    return "source:\n"
           "  uri: \"gst:videotestsrc is-live=true ! "
           "video/x-raw,width=320,height=240,framerate=30/1"
           " ! videoconvert ! appsink max-buffers=2 drop=true\"\n"
           "logging:\n  " +
           extra_logging + "\n";
  }
  fs::path dir_;
};

TEST_F(Blackbox, CheckConfigExitCodes) {
  const std::string good = write("good.yaml", live_config());
  const std::string bad = write("bad.yaml", "pipeline:\n  queue_capacity_frames: 0\n");
  {
    Proc p({TWINSIGHTD_PATH, "--check-config", good});
    EXPECT_EQ(p.wait_exit(30), 0);
    EXPECT_NE(p.output().find("OK"), std::string::npos) << p.output();
  }
  {
    Proc p({TWINSIGHTD_PATH, "--check-config", bad});
    EXPECT_EQ(p.wait_exit(30), 2);
    EXPECT_NE(p.output().find("pipeline.queue_capacity_frames"), std::string::npos) << p.output();
  }
  {
    Proc p({TWINSIGHT_CLI_PATH, "check-config", good, bad});
    EXPECT_EQ(p.wait_exit(30), 2);
    EXPECT_NE(p.output().find("good.yaml: OK"), std::string::npos) << p.output();
    EXPECT_NE(p.output().find("bad.yaml: pipeline.queue_capacity_frames"), std::string::npos);
  }
  {
    Proc p({TWINSIGHT_CLI_PATH, "check-config", good});
    EXPECT_EQ(p.wait_exit(30), 0);
  }
}

TEST_F(Blackbox, EveryShippedConfigChecksOk) {
  // config/scenarios/ belongs to the synthetic world and has its own validation.
  const std::string root = std::string(TWINSIGHT_SOURCE_DIR) + "/config/";
  std::vector<std::string> args = {TWINSIGHT_CLI_PATH, "check-config"};
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string p = e.path().string();
    if (p.find("/config/scenarios/") != std::string::npos || e.path().extension() != ".yaml")
      continue;
    if (p.find("/config/track_mot.yaml") != std::string::npos)
      continue;  // a `twinsight track` config
    args.push_back(p);
  }
  ASSERT_GE(args.size(), 7U);  // twinsight.yaml + 4 examples
  Proc cli(args);
  EXPECT_EQ(cli.wait_exit(60), 0) << cli.output();
  Proc d({TWINSIGHTD_PATH, "--check-config", root + "twinsight.yaml"});
  EXPECT_EQ(d.wait_exit(30), 0) << d.output();
}

TEST_F(Blackbox, BadCommandLineExits2) {
  Proc p({TWINSIGHTD_PATH, "--frobnicate"});
  EXPECT_EQ(p.wait_exit(30), 2);
  EXPECT_NE(p.output().find("--frobnicate"), std::string::npos) << p.output();
  EXPECT_NE(p.output().find("Usage: twinsightd"), std::string::npos) << p.output();
}

TEST_F(Blackbox, BadRunForFramesExits2NamingTheValue) {
  for (const char* v : {"0", "-3", "12x", "2000000000"}) {
    Proc p({TWINSIGHTD_PATH, "--run-for-frames", v});
    EXPECT_EQ(p.wait_exit(30), 2) << v;
    EXPECT_NE(p.output().find(std::string("--run-for-frames: got '") + v + "'"), std::string::npos)
        << p.output();
  }
}

TEST_F(Blackbox, MissingCameraAtStartUpExits2WithClearError) {
  const std::string cfg = write("cam.yaml", "source:\n  uri: v4l2:/dev/video99\n");
  Proc p({TWINSIGHTD_PATH, "--config", cfg});
  EXPECT_EQ(p.wait_exit(30), 2);
  EXPECT_NE(p.output().find("cannot open source.uri 'v4l2:/dev/video99'"), std::string::npos)
      << p.output();
}

TEST_F(Blackbox, MalformedYamlAndUnreadableVideoExit2) {
  {
    Proc p({TWINSIGHTD_PATH, "--config", write("m.yaml", "source: {uri: [\n")});
    EXPECT_EQ(p.wait_exit(30), 2);
    EXPECT_NE(p.output().find("m.yaml: YAML syntax error"), std::string::npos) << p.output();
  }
  {
    const std::string junk = write("junk.avi", "not a video at all");
    Proc p({TWINSIGHTD_PATH, "--config", write("v.yaml", "source: {uri: 'file:" + junk + "'}\n")});
    EXPECT_EQ(p.wait_exit(30), 2);
    EXPECT_NE(p.output().find("junk.avi"), std::string::npos) << p.output();
  }
}

TEST_F(Blackbox, RunsOnVideoTestSrcPrintsStatusAndStopsOnSigterm) {
  const std::string cfg = write("live.yaml", live_config());
  Proc p({TWINSIGHTD_PATH, "--config", cfg});
  ASSERT_NE(p.wait_for("ready:", 30), std::string::npos) << p.output();
  // Two status lines with frames flowing (the first may cover a partial period).
  const std::size_t first = p.wait_for("state=streaming", 30);
  ASSERT_NE(first, std::string::npos) << p.output();
  ASSERT_NE(p.wait_for("state=streaming", 30, first + 1), std::string::npos) << p.output();
  EXPECT_NE(p.output().find("fps_in="), std::string::npos);
  EXPECT_NE(p.output().find("packets in/out/bad/unknown="), std::string::npos);
  const auto t0 = Clock::now();
  p.signal(SIGTERM);
  const int rc = p.wait_exit(10);  // hang guard; the bar is 1 s, printed below
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::printf("SIGTERM -> exit in %.0f ms\n", ms);
  EXPECT_EQ(rc, 0) << p.output();
  EXPECT_NE(p.output().find("received SIGTERM, stopping"), std::string::npos);
  EXPECT_NE(p.output().find("final status ("), std::string::npos) << p.output();
}

TEST_F(Blackbox, SigintStopsCleanly) {
  Proc p({TWINSIGHTD_PATH, "--config", write("live.yaml", live_config())});
  ASSERT_NE(p.wait_for("ready:", 30), std::string::npos) << p.output();
  p.signal(SIGINT);
  EXPECT_EQ(p.wait_exit(10), 0) << p.output();
}

TEST_F(Blackbox, SighupAppliesTunableAndReportsRestartOnlyKeys) {
  const std::string cfg = write("live.yaml", live_config("status_period_s: 0.2"));
  Proc p({TWINSIGHTD_PATH, "--config", cfg});
  ASSERT_NE(p.wait_for("state=streaming", 30), std::string::npos) << p.output();
  std::string changed = live_config("status_period_s: 0.3\n  level: debug");
  changed.replace(changed.find("width=320"), 9, "width=640");  // restart-only: source.uri
  replace(cfg, changed);
  p.signal(SIGHUP);
  ASSERT_NE(p.wait_for("reload: generation 2: logging.status_period_s: 0.2 -> 0.3", 30),
            std::string::npos)
      << p.output();
  EXPECT_NE(p.wait_for("reload: needs restart, not applied: source.uri", 5), std::string::npos)
      << p.output();
  // The pipeline thread picks the snapshot up at the next frame ...
  const std::size_t at = p.wait_for("pipeline: config generation 2 in effect from frame", 30);
  ASSERT_NE(at, std::string::npos) << p.output();
  // ... and the status line reports the new generation; debug level is in effect.
  EXPECT_NE(p.wait_for("cfg=2", 30, at), std::string::npos) << p.output();
  // The source was not restarted: still the 320-wide pipeline.
  EXPECT_EQ(p.output().find("reopened"), std::string::npos);
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_exit(10), 0);
}

TEST_F(Blackbox, SighupWithBrokenFileKeepsRunningConfig) {
  const std::string cfg = write("live.yaml", live_config());
  Proc p({TWINSIGHTD_PATH, "--config", cfg});
  ASSERT_NE(p.wait_for("state=streaming", 30), std::string::npos) << p.output();
  replace(cfg, "logging:\n  status_period_s: -4\n");
  p.signal(SIGHUP);
  const std::size_t at = p.wait_for("reload rejected, keeping the running config", 30);
  ASSERT_NE(at, std::string::npos) << p.output();
  EXPECT_NE(p.output().find("logging.status_period_s", at), std::string::npos) << p.output();
  // Still alive and streaming on generation 1 after the rejected reload.
  const std::size_t later = p.wait_for("state=streaming", 30, at);
  ASSERT_NE(later, std::string::npos) << p.output();
  EXPECT_NE(p.wait_for("cfg=1", 30, later), std::string::npos);
  // A fixed file is then accepted.
  replace(cfg, live_config("status_period_s: 0.25"));
  p.signal(SIGHUP);
  EXPECT_NE(p.wait_for("reload: generation 2", 30, at), std::string::npos) << p.output();
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_exit(10), 0);
}

TEST_F(Blackbox, VideoFileRunsToTheEndAndExits0) {
  const std::string video = (dir_ / "clip.avi").string();
  {
    cv::VideoWriter w(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(160, 120));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 45; ++i) w.write(cv::Mat(120, 160, CV_8UC3, cv::Scalar(i, 2 * i, 90)));
  }
  const std::string cfg = write("file.yaml", "source:\n  uri: 'file:" + video +
                                                 "'\n  on_end: stop\npipeline:\n  consume: oldest\n"
                                                 "  queue_capacity_frames: 64\n");
  Proc p({TWINSIGHTD_PATH, "--config", cfg});
  EXPECT_EQ(p.wait_exit(60), 0) << p.output();
  EXPECT_NE(p.output().find("source ended"), std::string::npos) << p.output();
  EXPECT_NE(p.output().find("45 frames captured"), std::string::npos) << p.output();
}

// `n` 80 x 60 PNG frames 0000.png, ... in `folder`; the folder, or empty when one cannot be written.
fs::path write_frames(const fs::path& folder, int n) {
  fs::create_directories(folder);
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", i);
    if (!cv::imwrite((folder / name).string(), cv::Mat(60, 80, CV_8UC3, cv::Scalar(i, 9, 90)))) return {};
  }
  return folder;
}

TEST_F(Blackbox, RunForFramesStopsAfterExactlyThatManyFrames) {
  // A folder of 45 frames that would loop forever (on_end: reopen); the pipeline takes every
  // frame (consume: oldest), so the stop is at frame 20 whatever the machine's speed.
  const fs::path frames = write_frames(dir_ / "frames", 45);
  ASSERT_FALSE(frames.empty());
  const std::string cfg =
      write("frames.yaml", "source:\n  uri: 'folder:" + frames.string() +
                               "'\n  on_end: reopen\npipeline:\n"
                               "  consume: oldest\n  queue_capacity_frames: 64\n");
  Proc p({TWINSIGHTD_PATH, "--config", cfg, "--run-for-frames", "20"});
  EXPECT_EQ(p.wait_exit(120), 0) << p.output();
  EXPECT_NE(p.output().find("--run-for-frames 20 processed, stopping"), std::string::npos)
      << p.output();
  EXPECT_NE(p.output().find(" 20 processed,"), std::string::npos) << p.output();
}

TEST_F(Blackbox, ARaisedSmallestWindowIsLoggedAtStartUp) {
  const fs::path frames = write_frames(dir_ / "frames", 3);
  ASSERT_FALSE(frames.empty());
  const std::string cfg =
      write("small.yaml", "source:\n  uri: 'folder:" + frames.string() +
                              "'\npipeline:\n  consume: oldest\ndetector:\n  min_window_h_px: 20\n");
  Proc p({TWINSIGHTD_PATH, "--config", cfg, "--run-for-frames", "2"});
  EXPECT_EQ(p.wait_exit(120), 0) << p.output();
  // The shipped 64 px window with the upscaled octave reaches 0.4 x 64 = 25.6 px.
  EXPECT_NE(p.output().find("[warning] detector.min_window_h_px 20 is below the smallest window "
                            "height the model scans (0.4 x its 64 px window): using 25.6 px"),
            std::string::npos)
      << p.output();
}

TEST_F(Blackbox, RunForSecondsOnTheEmbeddedDefault) {
  // No --config and (normally) no /etc/twinsight/twinsight.yaml: the embedded default.
  if (fs::exists("/etc/twinsight/twinsight.yaml")) GTEST_SKIP() << "/etc config present";
  Proc p({TWINSIGHTD_PATH, "--run-for-s", "1.5"});
  EXPECT_EQ(p.wait_exit(60), 0) << p.output();
  EXPECT_NE(p.output().find("config <embedded default>"), std::string::npos) << p.output();
  EXPECT_NE(p.output().find("--run-for-s 1.5 elapsed"), std::string::npos) << p.output();
}

TEST_F(Blackbox, SystemdNotifyReadyStatusAndWatchdog) {
  // Stand in for systemd: a datagram socket in NOTIFY_SOCKET, watchdog 0.4 s.
  const std::string sock_path = (dir_ / "notify.sock").string();
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(sock_path.size(), sizeof addr.sun_path);
  std::strcpy(addr.sun_path, sock_path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  Proc p({TWINSIGHTD_PATH, "--config", write("live.yaml", live_config())},
         {{"NOTIFY_SOCKET", sock_path}, {"WATCHDOG_USEC", "400000"}});
  std::string got;
  int watchdogs = 0;
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline &&
         (watchdogs < 3 || got.find("STATUS=streaming:") == std::string::npos)) {
    pollfd pfd{fd, POLLIN, 0};
    if (::poll(&pfd, 1, 100) <= 0) continue;
    char buf[512];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) continue;
    const std::string msg(buf, static_cast<std::size_t>(n));
    if (msg.find("WATCHDOG=1") != std::string::npos) ++watchdogs;
    got += msg + "\n";
  }
  ::close(fd);
  EXPECT_NE(got.find("READY=1"), std::string::npos) << got;
  EXPECT_LT(got.find("READY=1"), got.find("WATCHDOG=1")) << got;
  EXPECT_GE(watchdogs, 3) << got;
  EXPECT_NE(got.find("STATUS=streaming:"), std::string::npos) << got;
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_exit(10), 0) << p.output();
}

}  // namespace

namespace {

TEST_F(Blackbox, ListenReceivesTheDaemonsAuthenticatedPosePackets) {
  const std::string key = write("team.key", "00112233445566778899aabbccddeeff0011223344556677\n");
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  const int port = 17600 + static_cast<int>(::getpid() % 300);
  const std::string cfg =
      write("pose.yaml", live_config() + "pose_output:\n  enabled: true\n  team_id: 4\n"
                             "  observer_id: 2\n  port: " + std::to_string(port) +
                             "\n  key_file: " + key + "\n");
  Proc listen({TWINSIGHT_CLI_PATH, "listen", "--key", key, "--port", std::to_string(port),
               "--count", "3", "--timeout-s", "60"});
  Proc d({TWINSIGHTD_PATH, "--config", cfg, "--run-for-s", "30"});
  ASSERT_NE(d.wait_for("pose output to", 30), std::string::npos) << d.output();
  EXPECT_EQ(listen.wait_exit(60), 0) << listen.output();
  EXPECT_NE(listen.output().find("accepted=3"), std::string::npos) << listen.output();
  EXPECT_NE(listen.output().find("team=4 observer=2"), std::string::npos) << listen.output();
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(30), 0) << d.output();

  // A key that others can read is refused at start-up, naming the file.
  fs::permissions(key, fs::perms::group_read, fs::perm_options::add);
  Proc bad({TWINSIGHTD_PATH, "--config", cfg, "--run-for-s", "5"});
  EXPECT_EQ(bad.wait_exit(30), 2) << bad.output();
  EXPECT_NE(bad.output().find(key), std::string::npos) << bad.output();
}

}  // namespace
