// The shipped Wireshark dissectors (data/wireshark/*.lua) against the project's own codecs:
// datagrams made by the encoders go into a pcap, Debian's tshark decodes it with the
// dissectors, and every field tshark prints must equal what the decoders give (bz2 payloads
// decompressed by net::bz2_decompress; floats as tshark prints them: f32 with 6 significant
// digits, f64 with 15).
// Env: TWINSIGHT_WIRESHARK_DIR (the .lua files; ctest sets the packaged copies),
//      TSHARK (default: tshark on PATH).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "twinsight/net/bz2.hpp"
#include "twinsight/net/nimbro_packet.hpp"
#include "twinsight/net/robot_heading.hpp"
#include "twinsight/pose/pose_wire.hpp"
#include "wireshark/pcap_writer.hpp"

namespace twinsight {
namespace {
namespace fs = std::filesystem;

using Fields = std::map<std::string, std::string>;  // field -> what tshark should print

std::string f32(float v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", static_cast<double>(v));
  return b;
}
std::string f64(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.15g", v);
  return b;
}
std::string hex(std::span<const std::uint8_t> bytes) {
  std::string s;
  char b[3];
  for (std::uint8_t x : bytes) {
    std::snprintf(b, sizeof b, "%02x", x);
    s += b;
  }
  return s;
}
std::string hex_u(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%0*x", digits, v);
  return b;
}
/// Appends one occurrence (tshark joins repeated fields with ',').
void add(Fields& f, const std::string& key, const std::string& v) {
  auto [it, fresh] = f.emplace(key, v);
  if (!fresh) it->second += "," + v;
}

/// What the project's decoders say about one NimbRo datagram.
Fields expect_nimbro(const std::vector<std::uint8_t>& d) {
  net::PacketView v;
  EXPECT_EQ(net::parse_packet(d, v), net::PacketResult::kOk);
  Fields f;
  f["nimbro_tt.frag_id"] = std::to_string(v.frag_id);
  f["nimbro_tt.msg_id"] = std::to_string(v.msg_id);
  f["nimbro_tt.payload_length"] = std::to_string(v.payload.size());
  f["nimbro_tt.payload"] = hex(v.payload);
  if (v.kind == net::PacketKind::kData) {
    f["nimbro_tt.kind"] = "data";
    f["nimbro_tt.payload_offset"] =
        std::to_string(net::kFirstMaxPayloadBytes + (v.frag_id - 1) * net::kDataMaxPayloadBytes);
    return f;
  }
  f["nimbro_tt.kind"] = "first";
  f["nimbro_tt.payload_offset"] = "0";
  f["nimbro_tt.topic_name"] = std::string(v.topic_name);
  f["nimbro_tt.topic_type"] = std::string(v.topic_type);
  f["nimbro_tt.topic_md5"] = net::md5_to_hex(v.md5);
  f["nimbro_tt.remaining_packets"] = std::to_string(v.remaining_packets);
  f["nimbro_tt.flags"] = hex_u(v.flags, 4);
  f["nimbro_tt.flags.compressed"] = (v.flags & net::kFlagCompressed) ? "1" : "0";
  f["nimbro_tt.flags.relay"] = (v.flags & net::kFlagRelay) ? "1" : "0";
  f["nimbro_tt.topic_msg_counter"] = std::to_string(v.topic_msg_counter);
  if (v.remaining_packets != 0 || v.payload.empty()) return f;  // not the whole message
  std::vector<std::uint8_t> message(v.payload.begin(), v.payload.end());
  if (v.flags & net::kFlagCompressed) {
    std::vector<std::uint8_t> raw;
    EXPECT_EQ(net::bz2_decompress(v.payload, 65536, raw), net::Bz2Result::kOk);
    f["nimbro_tt.decompressed_length"] = std::to_string(raw.size());
    message = raw;
  }
  net::RobotHeadingMsg m;
  if (v.topic_type == net::kRobotHeadingType &&
      net::deserialize(message, m) == net::RobotHeadingResult::kOk) {
    f["nimbro_tt.robot_heading.stamp_sec"] = std::to_string(m.stamp_sec);
    f["nimbro_tt.robot_heading.stamp_nsec"] = std::to_string(m.stamp_nsec);
    f["nimbro_tt.robot_heading.heading"] = f32(m.heading);
    f["nimbro_tt.robot_heading.orientation_x"] = f64(m.orientation_pr[0]);
    f["nimbro_tt.robot_heading.orientation_y"] = f64(m.orientation_pr[1]);
    f["nimbro_tt.robot_heading.orientation_z"] = f64(m.orientation_pr[2]);
    f["nimbro_tt.robot_heading.orientation_w"] = f64(m.orientation_pr[3]);
    f["nimbro_tt.robot_heading.fyaw"] = f32(m.fyaw_pr);
  }
  return f;
}

/// What the project's decoder (with the key) says about one pose packet.
Fields expect_pose(const std::vector<std::uint8_t>& d, const std::vector<std::uint8_t>& key) {
  pose::PosePacket p;
  EXPECT_EQ(pose::decode(d.data(), d.size(), key.data(), key.size(), p), pose::DecodeResult::kOk);
  Fields f;
  f["twinsight_pose.magic"] = "TWSP";
  f["twinsight_pose.version"] = std::to_string(p.version);
  f["twinsight_pose.robot_count"] = std::to_string(p.robots.size());
  f["twinsight_pose.team_id"] = std::to_string(p.team_id);
  f["twinsight_pose.observer_id"] = std::to_string(p.observer_id);
  f["twinsight_pose.reserved"] = "0x0000";
  f["twinsight_pose.flags"] = hex_u(p.flags, 8);
  f["twinsight_pose.flags.observer_pose"] = (p.flags & pose::kObserverPoseKnown) ? "1" : "0";
  f["twinsight_pose.flags.observer_heading"] =
      (p.flags & pose::kObserverHeadingKnown) ? "1" : "0";
  f["twinsight_pose.seq"] = std::to_string(p.seq);
  f["twinsight_pose.stamp_ns"] = std::to_string(p.stamp_ns);
  f["twinsight_pose.observer_field_x_m"] = f32(p.observer_field_x_m);
  f["twinsight_pose.observer_field_y_m"] = f32(p.observer_field_y_m);
  f["twinsight_pose.observer_field_heading_rad"] = f32(p.observer_field_heading_rad);
  if (p.version >= 2) {
    f["twinsight_pose.frame"] = std::to_string(static_cast<int>(p.frame));
    f["twinsight_pose.reserved2"] = "0x00";
    f["twinsight_pose.inputs"] = hex_u(p.inputs, 4);
    const char* const kInputs[] = {"heading", "head_joints", "trunk", "field_pose"};
    for (int i = 0; i < 4; ++i) {
      f[std::string("twinsight_pose.inputs.") + kInputs[i]] = std::to_string((p.inputs >> (2 * i)) & 3U);
    }
    f["twinsight_pose.inputs.static_camera"] = (p.inputs & pose::kInputsStaticCamera) ? "1" : "0";
    f["twinsight_pose.observer_cov_xx_m2"] = f32(p.observer_cov_xx_m2);
    f["twinsight_pose.observer_cov_xy_m2"] = f32(p.observer_cov_xy_m2);
    f["twinsight_pose.observer_cov_yy_m2"] = f32(p.observer_cov_yy_m2);
    f["twinsight_pose.observer_cov_theta_rad2"] = f32(p.observer_cov_theta_rad2);
  }
  f["twinsight_pose.mac"] = hex(std::span(d).subspan(d.size() - pose::kMacSize));
  static const char* const kStates[] = {"visible",        "predicted", "heading_identified",
                                        "position_only",  "fallen",    "field_position",
                                        "heading",        "velocity"};
  for (const pose::RobotPose& r : p.robots) {
    add(f, "twinsight_pose.robot.id", std::to_string(r.robot_id));
    add(f, "twinsight_pose.robot.reserved", "0x00");
    add(f, "twinsight_pose.robot.state", hex_u(r.state, 4));
    for (int b = 0; b < 8; ++b) {
      add(f, std::string("twinsight_pose.robot.state.") + kStates[b], (r.state >> b) & 1 ? "1" : "0");
    }
    add(f, "twinsight_pose.robot.x_m", f32(r.x_m));
    add(f, "twinsight_pose.robot.y_m", f32(r.y_m));
    add(f, "twinsight_pose.robot.field_x_m", f32(r.field_x_m));
    add(f, "twinsight_pose.robot.field_y_m", f32(r.field_y_m));
    add(f, "twinsight_pose.robot.heading_rad", f32(r.heading_rad));
    add(f, "twinsight_pose.robot.vx_m_s", f32(r.vx_m_s));
    add(f, "twinsight_pose.robot.vy_m_s", f32(r.vy_m_s));
    add(f, "twinsight_pose.robot.cov_xx_m2", f32(r.cov_xx_m2));
    add(f, "twinsight_pose.robot.cov_xy_m2", f32(r.cov_xy_m2));
    add(f, "twinsight_pose.robot.cov_yy_m2", f32(r.cov_yy_m2));
    add(f, "twinsight_pose.robot.confidence", f32(r.confidence));
    add(f, "twinsight_pose.robot.age_ms", std::to_string(r.age_ms));
  }
  return f;
}

std::string tshark_path() {
  const char* t = std::getenv("TSHARK");
  return t != nullptr && *t != '\0' ? t : "tshark";
}

class Dissectors : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* dir = std::getenv("TWINSIGHT_WIRESHARK_DIR");
    lua_dir_ = dir != nullptr && *dir != '\0' ? fs::path(dir)
                                              : fs::path(TWINSIGHT_SOURCE_DIR) / "wireshark";
    ASSERT_TRUE(fs::exists(lua_dir_ / "nimbro_tt.lua")) << lua_dir_;
    ASSERT_TRUE(fs::exists(lua_dir_ / "twinsight_pose.lua")) << lua_dir_;
    const std::string probe = tshark_path() + " --version >/dev/null 2>&1";
    ASSERT_EQ(std::system(probe.c_str()), 0)
        << "tshark not found or not runnable ('" << tshark_path()
        << "'): install Debian's tshark (scripts/setup does)";
    work_ = fs::temp_directory_path() / ("twinsight_dissect_" + std::to_string(::getpid()));
    fs::remove_all(work_);
    fs::create_directories(work_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(work_);
  }

  /// Runs tshark with both dissectors; one map per frame of the fields in `keys`.
  std::vector<Fields> run_tshark(const fs::path& pcap, const std::vector<std::string>& keys) {
    std::string cmd = tshark_path() + " -n -r '" + pcap.string() + "' -X lua_script:'" +
                      (lua_dir_ / "nimbro_tt.lua").string() + "' -X lua_script:'" +
                      (lua_dir_ / "twinsight_pose.lua").string() +
                      "' -T fields -E separator=/t -E occurrence=a -E aggregator=, -e frame.number";
    for (const std::string& k : keys) cmd += " -e " + k;
    cmd += " 2>'" + (work_ / "tshark.err").string() + "'";
    std::vector<Fields> out;
    FILE* p = ::popen(cmd.c_str(), "r");
    EXPECT_NE(p, nullptr) << cmd;
    if (p == nullptr) return out;
    std::string text;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
    const int status = ::pclose(p);
    std::ifstream err(work_ / "tshark.err");
    std::string err_text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << err_text;
    EXPECT_EQ(err_text.find("Lua"), std::string::npos) << "Lua error: " << err_text;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      std::vector<std::string> cols;
      std::size_t at = 0;
      for (;;) {
        const std::size_t tab = line.find('\t', at);
        cols.push_back(line.substr(at, tab == std::string::npos ? std::string::npos : tab - at));
        if (tab == std::string::npos) break;
        at = tab + 1;
      }
      EXPECT_EQ(cols.size(), keys.size() + 1) << line;
      Fields f;
      for (std::size_t i = 0; i < keys.size() && i + 1 < cols.size(); ++i) {
        if (!cols[i + 1].empty()) f[keys[i]] = cols[i + 1];
      }
      out.push_back(std::move(f));
    }
    return out;
  }

  /// Every frame: exactly the expected fields, each with the expected text.
  void check(const std::vector<Fields>& expected, const std::vector<Fields>& got) {
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      for (const auto& [k, v] : expected[i]) {
        const auto it = got[i].find(k);
        if (it == got[i].end()) {
          ADD_FAILURE() << "frame " << i + 1 << ": tshark printed no " << k << " (want " << v << ")";
        } else {
          EXPECT_EQ(it->second, v) << "frame " << i + 1 << ": " << k;
        }
      }
      for (const auto& [k, v] : got[i]) {
        EXPECT_TRUE(expected[i].count(k)) << "frame " << i + 1 << ": unexpected " << k << "=" << v;
      }
    }
  }

  static std::vector<std::string> keys_of(const std::vector<Fields>& frames) {
    std::vector<std::string> keys;
    std::map<std::string, bool> seen;
    for (const Fields& f : frames) {
      for (const auto& [k, v] : f) {
        if (!seen[k]) keys.push_back(k);
        seen[k] = true;
      }
    }
    return keys;
  }

  fs::path lua_dir_, work_;
};

TEST_F(Dissectors, NimbroAndPoseFieldsEqualTheDecoders) {
  std::mt19937 rng(20161);
  std::uniform_real_distribution<float> u(-10.0F, 10.0F);
  std::uniform_real_distribution<double> q(-1.0, 1.0);
  const test::UdpEndpoint robot{{10, 0, 0, 11}, 17101}, observer{{10, 0, 0, 5}, 17001};
  const test::UdpEndpoint pose_src{{10, 0, 0, 5}, 40001}, group{{239, 255, 43, 21}, 17010};
  std::vector<std::uint8_t> key(32);
  for (auto& b : key) b = static_cast<std::uint8_t>(rng());

  test::PcapWriter pcap((work_ / "wire.pcap").string());
  std::vector<Fields> expected;
  std::uint32_t t = 1'700'000'000;
  // RobotHeading broadcasts, plain and bz2, as a robot sends them.
  for (int i = 0; i < 8; ++i) {
    net::RobotHeadingMsg m;
    m.stamp_sec = 1000 + static_cast<std::uint32_t>(rng() % 100000);
    m.stamp_nsec = static_cast<std::uint32_t>(rng() % 1'000'000'000);
    m.heading = u(rng) / 3.0F;
    for (double& c : m.orientation_pr) c = q(rng);
    m.fyaw_pr = u(rng) / 3.0F;
    const auto counter = static_cast<std::uint16_t>(65530 + i);  // wraps
    for (const auto& d : net::encode_message(
             net::make_robot_heading_message(m, static_cast<std::uint16_t>(i), counter, i % 2))) {
      pcap.add_udp(t, static_cast<std::uint32_t>(i) * 33'000, robot, observer, d);
      expected.push_back(expect_nimbro(d));
    }
  }
  // A message over three datagrams (first + 2 data fragments).
  net::OutgoingMessage big;
  big.topic = "/vision/debug_blob";
  big.type = "std_msgs/UInt8MultiArray";
  big.md5 = *net::md5_from_hex("82373f1612381bb6ee473b5cd6f5d89c");
  big.msg_id = 9;
  big.topic_msg_counter = 1;
  big.payload.resize(3000);
  for (auto& b : big.payload) b = static_cast<std::uint8_t>(rng());
  const auto frags = net::encode_message(big);
  ASSERT_EQ(frags.size(), 3U);
  for (const auto& d : frags) {
    pcap.add_udp(t + 1, 0, robot, observer, d);
    expected.push_back(expect_nimbro(d));
  }
  // Another topic, bz2, in one datagram: decompressed, not decoded.
  net::OutgoingMessage other = big;
  other.msg_id = 10;
  other.compress_bz2 = true;
  other.payload.assign(600, 0);
  for (std::size_t i = 0; i < other.payload.size(); ++i) {
    other.payload[i] = static_cast<std::uint8_t>(i % 7 == 0 ? rng() : 'a' + i % 5);
  }
  const auto one = net::encode_message(other);
  ASSERT_EQ(one.size(), 1U);
  pcap.add_udp(t + 1, 1, robot, observer, one[0]);
  expected.push_back(expect_nimbro(one[0]));
  // Pose packets with 0, 1, 3 (wire version 1) and 16 robots (field frame).
  std::uint64_t seq = 1'766'000'000'000'000ULL;
  for (std::size_t n : {0U, 1U, 3U, 16U}) {
    pose::PosePacket p;
    p.team_id = static_cast<std::uint16_t>(rng());
    p.observer_id = static_cast<std::uint16_t>(rng() % 7);
    p.seq = seq++;
    p.stamp_ns = n == 1 ? -123'456'789 : static_cast<std::int64_t>(rng()) * 1'000'003;
    p.flags = static_cast<std::uint32_t>(n % 4);
    p.observer_field_x_m = u(rng);
    p.observer_field_y_m = u(rng);
    p.observer_field_heading_rad = u(rng) / 3.0F;
    if (n == 3) {
      p.version = pose::kWireVersionV1;  // the older receivers' layout
    } else {
      p.frame = n == 16 ? pose::PoseFrame::kField : pose::PoseFrame::kEgocentric;
      p.inputs = static_cast<std::uint16_t>(rng() & 0x1ff);
      p.observer_cov_xx_m2 = std::abs(u(rng)) / 10.0F;
      p.observer_cov_xy_m2 = u(rng) / 100.0F;
      p.observer_cov_yy_m2 = std::abs(u(rng)) / 10.0F;
      p.observer_cov_theta_rad2 = std::abs(u(rng)) / 50.0F;
    }
    for (std::size_t r = 0; r < n; ++r) {
      pose::RobotPose rp;
      rp.robot_id = r % 4 == 3 ? pose::kUnidentifiedRobot : static_cast<std::uint8_t>(r + 1);
      rp.state = static_cast<std::uint16_t>(rng() & 0xff);
      rp.x_m = u(rng);
      rp.y_m = u(rng);
      rp.field_x_m = u(rng);
      rp.field_y_m = u(rng);
      rp.heading_rad = u(rng) / 3.0F;
      rp.vx_m_s = u(rng) / 10.0F;
      rp.vy_m_s = u(rng) / 10.0F;
      rp.cov_xx_m2 = std::abs(u(rng)) / 100.0F;
      rp.cov_xy_m2 = u(rng) / 1000.0F;
      rp.cov_yy_m2 = std::abs(u(rng)) / 100.0F;
      rp.confidence = std::abs(u(rng)) / 10.0F;
      rp.age_ms = static_cast<std::uint32_t>(rng() % 100000);
      p.robots.push_back(rp);
    }
    std::vector<std::uint8_t> d;
    ASSERT_EQ(pose::encode(p, key, d), pose::EncodeResult::kOk);
    pcap.add_udp(t + 2, static_cast<std::uint32_t>(n), pose_src, group, d);
    expected.push_back(expect_pose(d, key));
  }
  // The heuristic dissector: a pose packet on another port.
  {
    pose::PosePacket p;
    p.team_id = 3;
    p.seq = seq++;
    p.robots.resize(2);
    std::vector<std::uint8_t> d;
    ASSERT_EQ(pose::encode(p, key, d), pose::EncodeResult::kOk);
    pcap.add_udp(t + 3, 0, pose_src, {{239, 255, 43, 21}, 27010}, d);
    expected.push_back(expect_pose(d, key));
  }
  pcap.close();

  check(expected, run_tshark(work_ / "wire.pcap", keys_of(expected)));
}

}  // namespace
}  // namespace twinsight
