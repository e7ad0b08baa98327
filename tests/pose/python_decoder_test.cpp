// scripts/pose_listen.py (stdlib-only Python decoder) against the C++ encoder: same fields,
// same MAC verdicts, same key-file policy, and real multicast reception.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <regex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pose/test_util.hpp"
#include "twinsight/pose/pose_packet.hpp"
#include "twinsight/pose/pose_sender.hpp"

namespace twinsight::pose {
namespace {

using namespace std::chrono_literals;

const std::string kScript = std::string(TWINSIGHT_SOURCE_DIR) + "/scripts/pose_listen.py";

struct ScriptRun {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr.
};

ScriptRun run(const std::string& args) {
  const std::string cmd = "python3 " + kScript + " " + args + " 2>&1";
  ScriptRun r;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string hex(const std::vector<std::uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::uint8_t x : b) {
    s += d[x >> 4];
    s += d[x & 15];
  }
  return s;
}

/// The flat ("key", value-token) sequence of a one-line JSON object.
std::vector<std::pair<std::string, std::string>> tokens(const std::string& json) {
  static const std::regex re("\"([a-z_0-9]+)\":(null|-?[0-9][0-9eE.+-]*|\\[)");
  std::vector<std::pair<std::string, std::string>> t;
  for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator();
       ++it) {
    t.emplace_back((*it)[1].str(), (*it)[2].str());
  }
  return t;
}

/// Integers must print identically; floats must parse to the same double (the two sides
/// choose the shortest round-trip digits but may format them differently, e.g. "1" vs "1.0").
void expect_same_json(const std::string& cpp, const std::string& py) {
  const auto a = tokens(cpp);
  const auto b = tokens(py);
  ASSERT_EQ(a.size(), b.size()) << "C++:    " << cpp << "\nPython: " << py;
  ASSERT_GT(a.size(), 9U);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first) << i;
    const bool is_float = a[i].second.find_first_of(".eE") != std::string::npos ||
                          b[i].second.find_first_of(".eE") != std::string::npos;
    if (is_float && a[i].second != "null" && b[i].second != "null") {
      EXPECT_EQ(std::strtod(a[i].second.c_str(), nullptr),
                std::strtod(b[i].second.c_str(), nullptr))
          << a[i].first << ": " << a[i].second << " vs " << b[i].second;
    } else {
      EXPECT_EQ(a[i].second, b[i].second) << a[i].first;
    }
  }
}

class PythonDecoder : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("python3 -c 'import hmac' >/dev/null 2>&1") != 0) {
      GTEST_SKIP() << "python3 not available";
    }
    key_path_ = dir_.file("team.key");
    ASSERT_TRUE(test::write_file(key_path_, test::kTestKeyHex, 0600));
  }
  static PosePacket sample() {
    PosePacket p;
    p.team_id = 65535;
    p.observer_id = 1;
    p.seq = std::numeric_limits<std::uint64_t>::max() - 1;  // beyond a double's 2^53
    p.stamp_ns = -123'456'789'012'345'678;
    p.flags = kObserverPoseKnown | kObserverHeadingKnown | (1U << 31);
    p.observer_field_x_m = -4.1F;
    p.observer_field_y_m = 1e-30F;
    p.observer_field_heading_rad = 3.14159274F;
    p.frame = PoseFrame::kField;
    p.inputs = kInputsStaticCamera | 0x1B;  // heading fresh, joints stale, trunk missing
    p.observer_cov_xx_m2 = 0.04F;
    p.observer_cov_xy_m2 = -0.001F;
    p.observer_cov_yy_m2 = std::numeric_limits<float>::quiet_NaN();
    p.observer_cov_theta_rad2 = 0.0025F;
    for (int i = 0; i < 3; ++i) {
      RobotPose r;
      r.robot_id = i == 2 ? kUnidentifiedRobot : static_cast<std::uint8_t>(i + 1);
      r.state = static_cast<std::uint16_t>(kVisible | kHeadingIdentified | (i << 3));
      r.x_m = 0.1F * static_cast<float>(i + 1);
      r.y_m = -123456.789F;
      r.field_x_m = 1e15F;
      r.field_y_m = std::numeric_limits<float>::denorm_min();
      r.heading_rad = -3.0F;
      r.vx_m_s = 1.0F;
      r.vy_m_s = -0.0F;
      r.cov_xx_m2 = std::numeric_limits<float>::max();
      r.cov_xy_m2 = i == 1 ? std::numeric_limits<float>::quiet_NaN() : 0.333333F;
      r.cov_yy_m2 = std::numeric_limits<float>::infinity();
      r.confidence = 0.5F;
      r.age_ms = 4'000'000'000U;
      p.robots.push_back(r);
    }
    return p;
  }
  test::TempDir dir_;
  std::string key_path_;
};

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> lines;
  std::size_t b = 0;
  for (std::size_t e; (e = s.find('\n', b)) != std::string::npos; b = e + 1) {
    lines.push_back(s.substr(b, e - b));
  }
  if (b < s.size()) lines.push_back(s.substr(b));
  return lines;
}

TEST_F(PythonDecoder, DecodesCppPacketsIdentically) {
  std::vector<PosePacket> packets;
  std::string args = "--key " + key_path_ + " --decode-hex";
  for (std::size_t robots : {std::size_t{0}, std::size_t{3}, kMaxRobots, std::size_t{2}}) {
    PosePacket p = sample();
    p.robots.resize(robots, p.robots.empty() ? RobotPose{} : p.robots.back());
    if (robots == 2) p.version = kWireVersionV1;  // the previous version, decoded alike
    std::vector<std::uint8_t> bytes;
    ASSERT_EQ(encode(p, test::test_key().bytes(), bytes), EncodeResult::kOk);
    args += " " + hex(bytes);
    packets.push_back(p);
  }
  const ScriptRun r = run(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = lines_of(r.output);
  ASSERT_EQ(lines.size(), packets.size()) << r.output;
  for (std::size_t i = 0; i < packets.size(); ++i) {
    SCOPED_TRACE(i);
    expect_same_json(to_json(packets[i]), lines[i]);
  }
  EXPECT_NE(lines[1].find("\"seq\":18446744073709551614"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("\"cov_xy_m2\":null"), std::string::npos) << lines[1];  // NaN
  EXPECT_NE(lines[1].find("\"frame\":\"field\",\"inputs\":283,\"input_status\":{\"heading\":"
                          "\"fresh\",\"head_joints\":\"stale\",\"trunk\":\"missing\","
                          "\"field_pose\":\"not_used\"},\"static_camera\":true"),
            std::string::npos)
      << lines[1];
  EXPECT_EQ(lines[3].find("\"frame\""), std::string::npos) << lines[3];  // v1: no such field
}

TEST_F(PythonDecoder, RejectsForgedAndMalformedPackets) {
  std::vector<std::uint8_t> bytes;
  ASSERT_EQ(encode(sample(), test::test_key().bytes(), bytes), EncodeResult::kOk);
  struct Case {
    std::vector<std::uint8_t> data;
    const char* expected;
  };
  std::vector<Case> cases;
  auto flipped = bytes;
  flipped[20] ^= 1;
  cases.push_back({flipped, "rejected: bad_mac"});
  auto mac = bytes;
  mac.back() ^= 0x80;
  cases.push_back({mac, "rejected: bad_mac"});
  auto v3 = bytes;
  v3[4] = 3;
  cases.push_back({v3, "rejected: bad_version"});
  auto v1_claim = bytes;  // a v2 packet claiming v1: the layouts' lengths differ
  v1_claim[4] = 1;
  cases.push_back({v1_claim, "rejected: bad_length"});
  auto magic = bytes;
  magic[1] = 'X';
  cases.push_back({magic, "rejected: bad_magic"});
  auto longer = bytes;
  longer.push_back(0);
  cases.push_back({longer, "rejected: bad_length"});
  auto many = bytes;
  many[5] = 17;
  cases.push_back({many, "rejected: too_many_robots"});
  cases.push_back(
      {std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 59), "rejected: too_short"});
  cases.push_back({bytes, "{\"version\":2,"});  // the unmodified packet still decodes
  PosePacket old = sample();
  old.version = kWireVersionV1;
  std::vector<std::uint8_t> v1;
  ASSERT_EQ(encode(old, test::test_key().bytes(), v1), EncodeResult::kOk);
  cases.push_back({v1, "{\"version\":1,"});  // the previous version decodes too
  std::string args = "--key " + key_path_ + " --decode-hex";
  for (const Case& c : cases) args += " " + hex(c.data);
  const ScriptRun r = run(args);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const auto lines = lines_of(r.output);
  ASSERT_EQ(lines.size(), cases.size()) << r.output;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(lines[i].rfind(cases[i].expected, 0), 0U) << i << ": " << lines[i];
  }
  // Right packet, wrong key.
  const std::string other = dir_.file("other.key");
  ASSERT_TRUE(test::write_file(other, std::string(64, 'e'), 0600));
  const ScriptRun w = run("--key " + other + " --decode-hex " + hex(bytes));
  EXPECT_EQ(w.exit_code, 3);
  EXPECT_EQ(w.output, "rejected: bad_mac\n");
}

TEST_F(PythonDecoder, RefusesAnOpenKeyFile) {
  const std::string open_key = dir_.file("open.key");
  ASSERT_TRUE(test::write_file(open_key, test::kTestKeyHex, 0644));
  const ScriptRun r = run("--key " + open_key + " --decode-hex 00");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("has mode 0644"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(open_key), std::string::npos) << r.output;
}

TEST_F(PythonDecoder, ListensToTheCppSenderOverLoopbackMulticast) {
  const int port = test::free_udp_port();
  boost::asio::io_context io;
  auto work = boost::asio::make_work_guard(io);
  std::thread net([&] { io.run(); });
  PoseOutputConfig c;
  c.port = port;
  c.team_id = 2;
  c.observer_id = 8;
  PoseSender tx(io, c, test::test_key(), 1000);
  ASSERT_TRUE(tx.open().is_ok());
  // Python needs a moment to start and join: send until it has its packets.
  std::atomic<bool> done{false};
  std::thread sender([&] {
    for (int i = 0; i < 4000 && !done; ++i) {
      PosePacket p = sample();
      p.robots.resize(1);
      (void)tx.send(p);
      std::this_thread::sleep_for(5ms);
    }
  });
  const ScriptRun r = run("--key " + key_path_ + " --port " + std::to_string(port) +
                          " --interface 127.0.0.1 --count 3 --timeout-s 20 --json");
  done = true;
  sender.join();
  work.reset();
  net.join();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("accepted=3 rejected=0"), std::string::npos) << r.output;
  int lines = 0;
  for (std::size_t pos = 0; (pos = r.output.find("{\"version\":2,\"team_id\":2,\"observer_id\":8",
                                                 pos)) != std::string::npos;
       ++pos) {
    ++lines;
  }
  EXPECT_EQ(lines, 3) << r.output;
}

}  // namespace
}  // namespace twinsight::pose
