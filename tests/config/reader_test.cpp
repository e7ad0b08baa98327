#include "twinsight/config/reader.hpp"

#include <gtest/gtest.h>

namespace twinsight::config {
namespace {

std::string error_of(const std::string& yaml, void (*parse)(const Map&)) {
  try {
    parse(Map::load_string(yaml, "test.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void parse_sample(const Map& root) {
  const Map t = root.map("tracker");
  double d = 50.0;
  int n = 3;
  bool b = false;
  std::string mode = "auto";
  t.read("max_distance_px", d, 0.0, 1000.0);
  t.read("buffer_length_frames", n, 1, 100);
  t.read("enabled", b);
  t.read_choice("mode", mode, {"auto", "manual"});
  t.finish();
  root.finish();
}

TEST(ConfigReader, AcceptsValidFile) {
  EXPECT_EQ(error_of("tracker: {max_distance_px: 20, buffer_length_frames: 5, enabled: true}",
                     parse_sample),
            "");
}

struct BadCase {
  const char* yaml;
  const char* expected_fragment;
};

TEST(ConfigReader, ErrorsNameFileKeyPathAndValue) {
  const BadCase cases[] = {
      {"tracker: {max_distance_px: -3}", "test.yaml: tracker.max_distance_px: got '-3'"},
      {"tracker: {max_distance_px: abc}", "tracker.max_distance_px: got 'abc', expected a number"},
      {"tracker: {buffer_length_frames: 2.5}", "tracker.buffer_length_frames: got '2.5'"},
      {"tracker: {enabled: maybe}", "tracker.enabled: got 'maybe', expected true or false"},
      {"tracker: {mode: fast}", "tracker.mode: got 'fast', expected one of: auto, manual"},
      {"tracker: {typo_px: 1}", "tracker.typo_px: unknown key"},
      {"trackr: {}", "test.yaml: trackr: unknown key"},
      {"tracker: [1, 2]", "tracker: got 'a sequence', expected a mapping"},
      {"tracker: {max_distance_px: [1]}", "tracker.max_distance_px: got 'a sequence'"},
      {"tracker: {max_distance_px: .nan}", "tracker.max_distance_px"},
      {"tracker: {: : :", "YAML syntax error at line 1"},
  };
  for (const auto& c : cases) {
    const std::string err = error_of(c.yaml, parse_sample);
    EXPECT_NE(err.find(c.expected_fragment), std::string::npos)
        << "yaml: " << c.yaml << "\nerror: " << err;
  }
}

TEST(ConfigReader, MissingFileNamesThePath) {
  try {
    Map::load_file("/nonexistent/twinsight.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/twinsight.yaml"), std::string::npos);
  }
}

TEST(ConfigReader, ListItemsCarryIndexInPath) {
  const Map root = Map::load_string("robots: [{id: 1}, {id: x}]", "r.yaml");
  const auto robots = root.list("robots");
  ASSERT_EQ(robots.size(), 2U);
  int id = 0;
  robots[0].read("id", id, 0, 10);
  EXPECT_EQ(id, 1);
  try {
    robots[1].read("id", id, 0, 10);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("r.yaml: robots[1].id: got 'x'"), std::string::npos);
  }
}

// Found by tests/fuzz/config_fuzz: a non-scalar key escaped as YAML::BadConversion.
TEST(ConfigReader, NonScalarKeyIsAConfigError) {
  for (const char* text : {"[a]: 1", "? {x: y}\n: 2", "~: 3", "logging:\n  [level]: info"}) {
    const Map root = Map::load_string(text, "k.yaml");
    (void)root.map("logging");
    try {
      root.map("logging").finish();
      root.finish();
      FAIL() << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("as a key, expected a plain key"), std::string::npos)
          << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("k.yaml: ", 0), 0U) << e.what();
    }
  }
}

}  // namespace
}  // namespace twinsight::config
