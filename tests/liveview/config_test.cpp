#include "twinsight/liveview/config.hpp"

#include <gtest/gtest.h>

namespace twinsight::liveview {
namespace {

LiveViewConfig parse(const std::string& yaml) {
  const config::Map root = config::Map::load_string(yaml, "t.yaml");
  const LiveViewConfig c = parse_live_view_config(root.map("live_view"));
  return c;
}

std::string error_of(const std::string& yaml) {
  try {
    (void)parse(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LiveViewConfig, DefaultsAreOffAndLocalhostOnly) {
  const LiveViewConfig c = parse("live_view: {}\n");
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.bind_address, "127.0.0.1");
  EXPECT_GT(c.port, 0);
  EXPECT_GT(c.max_fps, 0.0);
}

TEST(LiveViewConfig, ReadsEveryKey) {
  const LiveViewConfig c = parse(
      "live_view:\n  enabled: true\n  bind_address: '::1'\n  port: 0\n  max_fps: 5\n"
      "  jpeg_quality: 60\n  max_width_px: 640\n  max_clients: 2\n  client_timeout_s: 3\n"
      "  frame_wait_s: 1\n  thread_nice: 5\n  map_range_m: 12\n  map_size_px: 0\n");
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.bind_address, "::1");
  EXPECT_EQ(c.port, 0);
  EXPECT_DOUBLE_EQ(c.max_fps, 5);
  EXPECT_EQ(c.jpeg_quality, 60);
  EXPECT_EQ(c.max_width_px, 640);
  EXPECT_EQ(c.max_clients, 2);
  EXPECT_DOUBLE_EQ(c.client_timeout_s, 3);
  EXPECT_DOUBLE_EQ(c.frame_wait_s, 1);
  EXPECT_EQ(c.thread_nice, 5);
  EXPECT_DOUBLE_EQ(c.map_range_m, 12);
  EXPECT_EQ(c.map_size_px, 0);
}

TEST(LiveViewConfig, ErrorsNameFileKeyAndValue) {
  EXPECT_NE(error_of("live_view:\n  max_fps: 0\n").find("t.yaml: live_view.max_fps: got '0'"),
            std::string::npos);
  EXPECT_NE(error_of("live_view:\n  port: 70000\n").find("live_view.port: got '70000'"),
            std::string::npos);
  EXPECT_NE(error_of("live_view:\n  jpeg_quality: 101\n").find("live_view.jpeg_quality"),
            std::string::npos);
  const std::string addr = error_of("live_view:\n  bind_address: localhost\n");
  EXPECT_NE(addr.find("live_view.bind_address: got 'localhost'"), std::string::npos) << addr;
  EXPECT_NE(error_of("live_view:\n  fps: 3\n").find("live_view.fps"), std::string::npos);
}

TEST(LiveViewConfig, AccessTokenIsReadAndItsFormChecked) {
  EXPECT_TRUE(parse("live_view: {}\n").access_token.empty());
  EXPECT_EQ(parse("live_view: {access_token: our-team-live-view-1}\n").access_token,
            "our-team-live-view-1");
  const std::string e = error_of("live_view: {access_token: 'short'}\n");
  EXPECT_NE(e.find("live_view.access_token"), std::string::npos) << e;
  EXPECT_NE(e.find("16 to 128 characters"), std::string::npos) << e;
}

}  // namespace
}  // namespace twinsight::liveview
