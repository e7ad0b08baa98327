// Test helpers: the real sender's captures in tests/data/nimbro (see its README.md).
#pragma once
#include <fstream>
#include <string>
#include <vector>

#include "twinsight/net/capture.hpp"

namespace twinsight::net::testing {

inline std::string nimbro_fixture(const std::string& name) {
  return std::string(TWINSIGHT_TEST_DATA_DIR) + "/nimbro/" + name;
}

/// Writes `text` to the file `name` under the build folder (overwritten); its path.
inline std::string scratch_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(TWINSIGHT_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// Datagrams of NAME.jsonl.
inline std::vector<std::vector<std::uint8_t>> fixture_datagrams(const std::string& name) {
  std::vector<std::vector<std::uint8_t>> out;
  for (auto& d : read_capture_file(nimbro_fixture(name + ".jsonl")).datagrams) {
    out.push_back(std::move(d.bytes));
  }
  return out;
}

/// Published payloads (serialized_hex) of NAME.published.jsonl.
inline std::vector<std::vector<std::uint8_t>> fixture_published(const std::string& name) {
  return read_hex_field_lines(nimbro_fixture(name + ".published.jsonl"), "serialized_hex");
}

struct FixtureInfo {
  const char* name;
  std::size_t messages;
  std::size_t datagrams;
  const char* topic;
  const char* type;
  const char* md5;
  bool bz2;
};

inline const std::vector<FixtureInfo>& all_fixtures() {
  static const std::vector<FixtureInfo> k = {
      {"robot_heading_plain", 150, 150, "/robotmodel/robot_heading", "robotcontrol/RobotHeading",
       "03498d775622aafa1a40a02da1ef7cc8", false},
      {"robot_heading_bz2", 150, 150, "/robotmodel/robot_heading", "robotcontrol/RobotHeading",
       "03498d775622aafa1a40a02da1ef7cc8", true},
      {"large_fragmented", 60, 240, "/test/large_string", "std_msgs/String",
       "992ce8a1687cec8c8bd883ec73ca41d1", false},
      {"large_fragmented_bz2", 30, 150, "/test/large_string", "std_msgs/String",
       "992ce8a1687cec8c8bd883ec73ca41d1", true},
  };
  return k;
}

}  // namespace twinsight::net::testing
