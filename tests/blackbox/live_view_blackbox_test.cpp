// Black-box test of the live view: twinsightd on the synthetic demo with
// live_view on, and headless Chromium (Debian's chromium package) loading the
// page. The page marks <body data-frame-width="W"> and the title once the
// browser has decoded a frame of the MJPEG stream; the test fails when no
// frame arrived, and fails (no skip) when chromium is not installed.
// Times are only generous hang guards.
//
// TWINSIGHT_LIVE_VIEW_SCREENSHOT=FILE.png also keeps a screenshot of the page
// (how docs/live_view.png is made: see docs/live_view.md).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackbox/proc.hpp"

namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using twinsight::blackbox::Proc;

/// The chromium executable on PATH (or $TWINSIGHT_CHROMIUM), empty when none.
std::string find_chromium() {
  if (const char* e = std::getenv("TWINSIGHT_CHROMIUM"); e != nullptr && *e != '\0') return e;
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find(':', start), p.size());
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path cand = fs::path(p.substr(start, end - start)) / name;
      if (::access(cand.c_str(), X_OK) == 0) return cand.string();
    }
    start = end + 1;
  }
  return "";
}

/// GET `path` from 127.0.0.1:port with a raw socket (Connection: close); the whole reply.
std::string http_get(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  timeval tv{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string out;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    const std::string req = "GET " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
    if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(req.size())) {
      char buf[4096];
      ssize_t n = 0;
      while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) out.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return out;
}

class LiveViewBlackbox : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twinsight_lv_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The shipped config (the synthetic demo) with live_view set from `live_view`.
  std::string demo_config(const std::string& name, const YAML::Node& live_view) {
    YAML::Node root = YAML::LoadFile(TWINSIGHT_SOURCE_DIR "/config/twinsight.yaml");
    root["live_view"] = live_view;
    root["logging"]["status_period_s"] = 1.0;
    // Own UDP ports, so that a demo daemon running beside this test does not collide.
    const int base = 21000 + static_cast<int>(::getpid() % 4000) * 4;
    root["source"]["sim"]["heading_port"] = base;
    root["source"]["sim"]["first_source_port"] = base + 1;
    root["heading_receiver"]["port"] = base;
    YAML::Node robots = root["heading_receiver"]["robots"];
    for (std::size_t i = 0; i < robots.size(); ++i)
      robots[i]["port"] = base + 1 + static_cast<int>(i);
    const fs::path p = dir_ / name;
    YAML::Emitter e;
    e << root;
    std::ofstream(p) << e.c_str() << "\n";
    return p.string();
  }
  static int port_of(const std::string& log) {
    std::smatch m;
    static const std::regex re("live view on http://127\\.0\\.0\\.1:([0-9]+)/");
    return std::regex_search(log, m, re) ? std::stoi(m[1]) : -1;
  }
  fs::path dir_;
};

TEST_F(LiveViewBlackbox, HeadlessChromiumLoadsThePageAndGetsAFrame) {
  const std::string chromium = find_chromium();
  ASSERT_FALSE(chromium.empty())
      << "chromium not found on PATH: install Debian's chromium package (scripts/setup lists "
         "it) or set TWINSIGHT_CHROMIUM";
  YAML::Node lv;
  lv["enabled"] = true;
  lv["port"] = 0;
  lv["max_fps"] = 10;
  Proc d({TWINSIGHTD_PATH, "--config", demo_config("lv.yaml", lv), "--run-for-s", "240"});
  ASSERT_NE(d.wait_for("ready:", 60), std::string::npos) << d.output();
  const int port = port_of(d.output());
  ASSERT_GT(port, 0) << d.output();
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/";

  std::vector<std::string> args{chromium,
                                "--headless",
                                "--no-sandbox",
                                "--disable-gpu",
                                "--disable-quic",
                                "--no-first-run",
                                "--disable-background-networking",
                                "--disable-component-update",
                                "--disable-sync",
                                "--user-data-dir=" + (dir_ / "chromium-profile").string(),
                                "--window-size=1300,1000",
                                "--virtual-time-budget=6000",
                                "--dump-dom",
                                url};
  {
    Proc browser(args, {{"HOME", dir_.string()}});
    ASSERT_EQ(browser.wait_exit(180), 0) << browser.output();
    const std::string& page = browser.output();
    std::smatch m;
    ASSERT_TRUE(std::regex_search(page, m, std::regex("data-frame-width=\"([0-9]+)\""))) << page;
    EXPECT_EQ(std::stoi(m[1]), 1280) << "no frame reached the browser:\n" << page;
    EXPECT_NE(page.find("<title>twinsight live view: streaming 1280x720</title>"),
              std::string::npos)
        << page;
  }
  if (const char* shot = std::getenv("TWINSIGHT_LIVE_VIEW_SCREENSHOT"); shot && *shot) {
    // Give identification time to label the robots before the picture.
    ::sleep(20);
    args[args.size() - 2] = std::string("--screenshot=") + shot;
    Proc browser(args, {{"HOME", dir_.string()}});
    ASSERT_EQ(browser.wait_exit(180), 0) << browser.output();
    EXPECT_TRUE(fs::exists(shot)) << browser.output();
  }
  // The server's side of it.
  const std::string status = http_get(port, "/status.json");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(status, m, std::regex("\"frames_served\":([0-9]+)"))) << status;
  EXPECT_GE(std::stoll(m[1]), 1) << status;
  EXPECT_NE(status.find("\"status_line\":\"status: src="), std::string::npos) << status;

  d.signal(SIGTERM);
  EXPECT_EQ(d.wait_exit(60), 0) << d.output();
  EXPECT_NE(d.output().find("live_view: clients="), std::string::npos) << d.output();
  EXPECT_NE(d.output().find(" view="), std::string::npos) << d.output();  // its stage time
}

TEST_F(LiveViewBlackbox, OffByDefault) {
  YAML::Node lv;
  lv["port"] = 0;
  Proc d({TWINSIGHTD_PATH, "--config", demo_config("off.yaml", lv), "--run-for-s", "1"});
  EXPECT_EQ(d.wait_exit(60), 0) << d.output();
  EXPECT_EQ(d.output().find("live view on"), std::string::npos) << d.output();
  EXPECT_EQ(d.output().find(" view="), std::string::npos) << d.output();
}

TEST_F(LiveViewBlackbox, APortInUseFailsStartUpNamingIt) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  const int port = ntohs(a.sin_port);
  YAML::Node lv;
  lv["enabled"] = true;
  lv["port"] = port;
  Proc d({TWINSIGHTD_PATH, "--config", demo_config("busy.yaml", lv), "--run-for-s", "30"});
  EXPECT_EQ(d.wait_exit(60), 2) << d.output();
  ::close(fd);
  EXPECT_NE(d.output().find("live_view: cannot listen on 127.0.0.1:" + std::to_string(port)),
            std::string::npos)
      << d.output();
}

}  // namespace
