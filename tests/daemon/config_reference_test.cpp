// config/twinsight.yaml against the config schema: the committed file is the generated
// reference, an empty document is the shipped configuration, every range is enforced.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "twinsight/daemon/app_config.hpp"

namespace twinsight::daemon {
namespace {
namespace fs = std::filesystem;

std::string shipped_file() {
  std::ifstream in(fs::path(TWINSIGHT_SOURCE_DIR) / "config" / "twinsight.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every key of `c`, with its value, as the schema writes it.
std::string dump(const AppConfig& c) {
  config::Writer w;
  for (const auto& e : app_config_schema().entries()) e.write(c, w, 0);
  return w.text();
}

TEST(ConfigReference, ShippedFileIsTheGeneratedReference) {
  EXPECT_EQ(shipped_file(), reference_config_text())
      << "regenerate: twinsight check-config --print-reference > config/twinsight.yaml";
}

TEST(ConfigReference, EmptyDocumentIsTheShippedConfiguration) {
  const AppConfig shipped = load_app_config_text(shipped_file(), "twinsight.yaml");
  const AppConfig empty = load_app_config_text("", "empty.yaml");
  EXPECT_EQ(dump(empty), dump(shipped));
  EXPECT_EQ(dump(AppConfig{}), dump(shipped));
  EXPECT_EQ(empty.source.kind, shipped.source.kind);
  EXPECT_EQ(empty.source.target, shipped.source.target);
  EXPECT_EQ(empty.tracker.deletion, shipped.tracker.deletion);
  EXPECT_FALSE(shipped.tracker.image_heights.max_distance.has_value());
}

/// Every flat numeric key of `s` under `path`, set just outside its range, is rejected with
/// the key path; returns how many keys were tried.
template <typename T>
int expect_ranges_enforced(const config::Section<T>& s, const std::string& path) {
  int tried = 0;
  for (const auto& e : s.entries()) {
    if (e.key.empty() || e.range.empty() || e.range.front() != '[') continue;
    const std::string lo = e.range.substr(1, e.range.find(',') - 1);
    const bool is_int = e.range.find('.') == std::string::npos &&
                        e.range.find('e') == std::string::npos;
    // Below the minimum: an integer one less, a number 1% of its size (or 0.5) less.
    std::string below;
    if (is_int) {
      below = std::to_string(std::stoll(lo) - 1);
    } else {
      const double v = std::stod(lo);
      below = config::format_value(v - std::max(0.5, std::abs(v) * 0.01));
    }
    std::string yaml;
    std::string indent;
    std::string p;
    for (std::size_t start = 0;;) {
      const std::size_t dot = path.find('.', start);
      yaml += indent + path.substr(start, dot - start) + ":\n";
      indent += "  ";
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    yaml += indent + e.key + ": " + below + "\n";
    try {
      (void)load_app_config_text(yaml, "range.yaml");
      ADD_FAILURE() << path << "." << e.key << " accepted " << below;
    } catch (const config::ConfigError& err) {
      const std::string msg = err.what();
      EXPECT_NE(msg.find("range.yaml: " + path + "." + e.key + ": got '" + below + "'"),
                std::string::npos)
          << msg;
    }
    ++tried;
  }
  return tried;
}

TEST(ConfigReference, EveryRangeRejectsValuesBelowItWithTheKeyPath) {
  int tried = 0;
  tried += expect_ranges_enforced(io::source_config_schema(), "source");
  tried += expect_ranges_enforced(logging_config_schema(), "logging");
  tried += expect_ranges_enforced(pipeline_config_schema(), "pipeline");
  tried += expect_ranges_enforced(detect::detector_config_schema(), "detector");
  tried += expect_ranges_enforced(detect::size_gate_config_schema(), "size_gate");
  tried += expect_ranges_enforced(heading::heading_filter_config_schema(), "heading.filter");
  tried += expect_ranges_enforced(foot::foot_config_schema(), "foot");
  tried += expect_ranges_enforced(team::team_config_schema(), "team");
  tried += expect_ranges_enforced(geometry::camera_config_schema(), "camera");
  tried += expect_ranges_enforced(track::tracker_config_schema(), "tracker");
  tried += expect_ranges_enforced(ident::identifier_config_schema(), "identifier");
  tried += expect_ranges_enforced(net::heading_store_config_schema(), "heading_store");
  tried += expect_ranges_enforced(net::heading_store_config_schema(), "observer.store");
  tried += expect_ranges_enforced(net::heading_receiver_config_schema(), "heading_receiver");
  tried += expect_ranges_enforced(net::reassembler_config_schema(), "heading_receiver.reassembly");
  tried += expect_ranges_enforced(net::observer_config_schema(), "observer");
  tried += expect_ranges_enforced(geometry::kinematic_chain_config_schema(), "kinematics");
  tried += expect_ranges_enforced(pose::pose_output_config_schema(), "pose_output");
  tried += expect_ranges_enforced(liveview::live_view_config_schema(), "live_view");
  tried += expect_ranges_enforced(record::recording_config_schema(), "recording");
  EXPECT_GT(tried, 150);
}

TEST(ConfigReference, RestartListComesFromTheSchema) {
  std::vector<std::string> expected;
  app_config_schema().restart_paths("", expected);
  EXPECT_EQ(restart_only_keys(), expected);
  for (const char* k : {"source", "pipeline.queue_capacity_frames", "detector.model_path",
                        "heading", "camera.calibration_file", "identifier.robot_ids",
                        "heading_receiver", "observer", "pose_output", "live_view",
                        "recording"}) {
    EXPECT_NE(std::find(expected.begin(), expected.end(), k), expected.end()) << k;
  }
  EXPECT_EQ(std::find(expected.begin(), expected.end(), "tracker"), expected.end());
  // The file says so too.
  EXPECT_NE(shipped_file().find("calibration_file: data/camera/sim_1280x720.yaml # [restart]"),
            std::string::npos);
}

}  // namespace
}  // namespace twinsight::daemon
