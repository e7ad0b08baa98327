#include "twinsight/daemon/app_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace twinsight::daemon {
namespace {
namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AppConfig, EmbeddedDefaultIsTheShippedFile) {
  const fs::path file = fs::path(TWINSIGHT_SOURCE_DIR) / "config" / "twinsight.yaml";
  EXPECT_EQ(std::string(embedded_default_config()), read(file))
      << "the build must embed the current config/twinsight.yaml (re-run cmake)";
}

TEST(AppConfig, DefaultParses) {
  const AppConfig c = load_app_config_text(embedded_default_config(), kEmbeddedConfigName);
  EXPECT_EQ(c.source.kind, io::SourceKind::kSim);  // the synthetic demo
  EXPECT_EQ(c.identifier.robot_ids.size(), 3U);
  EXPECT_EQ(c.source.width_px, 1280);
  EXPECT_EQ(c.source.height_px, 720);
  EXPECT_EQ(c.source.fps_hz, 30);
  EXPECT_EQ(c.logging.level, "info");
  EXPECT_EQ(c.pipeline.queue_capacity_frames, 2);
  EXPECT_EQ(c.file, kEmbeddedConfigName);
}

TEST(AppConfig, ObserverAndKinematicsSections) {
  const AppConfig d = load_app_config_text(embedded_default_config(), kEmbeddedConfigName);
  EXPECT_EQ(d.observer.mode, net::ObserverMode::kStatic);  // the shipped default: fixed camera
  EXPECT_EQ(d.kinematics.trunk_height_m, 0.562);
  EXPECT_EQ(d.kinematics.camera.xyz_m, geometry::KinematicChainConfig{}.camera.xyz_m);
  const AppConfig c = load_app_config_text(
      "heading_receiver: {robots: [{id: 1, address: 127.0.0.1}, {id: 4, address: 127.0.0.1, "
      "port: 17104}]}\n"
      "identifier: {robot_ids: [1]}\n"
      "observer: {mode: state, own_robot_id: 4, port: 0, senders: [{address: 10.0.0.5}],\n"
      "           store: {stale_after_ms: 300}}\n"
      "kinematics: {trunk_height_m: 0.5, trunk_pitch_rad: 0.1}\n",
      "walk.yaml");
  EXPECT_EQ(c.observer.mode, net::ObserverMode::kState);
  EXPECT_EQ(c.observer.own_robot_id, 4);
  ASSERT_EQ(c.observer.senders.size(), 1U);
  EXPECT_EQ(c.observer.senders[0].address, "10.0.0.5");
  EXPECT_EQ(c.observer.senders[0].port, 0);
  EXPECT_EQ(c.observer.store.stale_after_ms, 300.0);
  EXPECT_EQ(c.kinematics.trunk_pitch_rad, 0.1);
  const auto& restart = restart_only_keys();
  EXPECT_NE(std::find(restart.begin(), restart.end(), "observer"), restart.end());
}

TEST(AppConfig, EmptyDocumentGivesDefaults) {
  const AppConfig c = load_app_config_text("", "empty.yaml");
  EXPECT_EQ(c.source.uri, "sim:crossing");  // the shipped demo (config/twinsight.yaml)
  EXPECT_DOUBLE_EQ(c.logging.status_period_s, 5.0);
  EXPECT_EQ(c.pipeline.consume, ConsumePolicy::kNewest);
}

// Tool configs under config/ carry sections the daemon does not have; they are
// reported, not failed (their own tests load them).
const char* const kPendingSections[] = {"mot"};  // `twinsight track` configs (track_mot.yaml)

TEST(AppConfig, EveryShippedConfigFileParses) {
  const fs::path root = fs::path(TWINSIGHT_SOURCE_DIR) / "config";
  int checked = 0;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory() && it->path().filename() == "scenarios") {
      it.disable_recursion_pending();  // validated by the sim component's tests
      continue;
    }
    const std::string ext = it->path().extension().string();
    if (!it->is_regular_file() || (ext != ".yaml" && ext != ".yml")) continue;
    const std::string err = check_config_file(it->path().string());
    bool pending = false;
    for (const char* s : kPendingSections) {
      if (err.find(": " + std::string(s) + ": unknown key") != std::string::npos) pending = true;
    }
    if (pending) {
      std::printf("note: %s is a tool config: %s\n", it->path().c_str(), err.c_str());
      continue;
    }
    EXPECT_EQ(err, "") << it->path();
    ++checked;
  }
  EXPECT_GE(checked, 5);  // twinsight.yaml + config/examples/*
}

struct Broken {
  const char* yaml;
  const char* key_path;  // must appear in the message
};

class BrokenConfig : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenConfig, ErrorNamesFileAndKeyPath) {
  const Broken& b = GetParam();
  try {
    (void)load_app_config_text(b.yaml, "broken.yaml");
    FAIL() << "accepted:\n" << b.yaml;
  } catch (const config::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("broken.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(b.key_path), std::string::npos) << "wanted '" << b.key_path << "' in: " << msg;
  }
}

const Broken kBroken[] = {
    {"sourc: {}\n", "sourc: unknown key"},
    {"source: {uri: 'rtsp://cam'}\n", "source.uri"},
    {"source: {uri: 'gst:videotestsrc ! fakesink'}\n", "source.uri"},
    {"source: {uri: 'v4l2:'}\n", "source.uri"},
    {"source: {width_px: -1}\n", "source.width_px"},
    {"source: {height_px: wide}\n", "source.height_px"},
    {"source: {fps_hz: 0}\n", "source.fps_hz"},
    {"source: {pixel_format: h264}\n", "source.pixel_format"},
    {"source: {buffer_count: 1}\n", "source.buffer_count"},
    {"source: {controls: {exposure_100us: 2.5e9}}\n", "source.controls.exposure_100us"},
    {"source: {controls: {exposure_auto: maybe}}\n", "source.controls.exposure_auto"},
    {"source: {controls: {iso: 100}}\n", "source.controls.iso"},
    {"source: {controls: [1, 2]}\n", "source.controls"},
    {"source: {read_timeout_ms: 5}\n", "source.read_timeout_ms"},
    {"source: {playback_fps: -3}\n", "source.playback_fps"},
    {"source: {on_end: explode}\n", "source.on_end"},
    {"source: {reopen_initial_ms: 1000, reopen_max_ms: 10}\n", "source.reopen_max_ms"},
    {"logging: {level: loud}\n", "logging.level"},
    {"logging: {status_period_s: 0}\n", "logging.status_period_s"},
    {"logging: {status_period_s: [1]}\n", "logging.status_period_s"},
    {"logging: {colour: true}\n", "logging.colour"},
    {"pipeline: {queue_capacity_frames: 0}\n", "pipeline.queue_capacity_frames"},
    {"pipeline: {queue_capacity_frames: 1.5}\n", "pipeline.queue_capacity_frames"},
    {"pipeline: {consume: random}\n", "pipeline.consume"},
    {"pipeline: {watchdog_stall_s: .nan}\n", "pipeline.watchdog_stall_s"},
    {"pipeline: 3\n", "pipeline"},
    {"source: {uri: [a, b]}\n", "source.uri"},
    {"source: {\n  uri: x\n", "line"},            // YAML syntax error names the line
    {"- just\n- a list\n", "<top level>"},
    {"observer: {mode: tripod}\n", "observer.mode"},
    {"observer: {port: -1}\n", "observer.port"},
    {"observer: {bind_address: here}\n", "observer.bind_address"},
    {"observer: {senders: [{address: 127.0.0.1, port: 99999}]}\n", "observer.senders[0].port"},
    {"observer: {store: {max_gap_ms: 0}}\n", "observer.store.max_gap_ms"},
    {"observer: {store: {extrapolation: cubic}}\n", "observer.store.extrapolation"},
    {"kinematics: {trunk_height_m: 5}\n", "kinematics.trunk_height_m"},
    {"kinematics: {camera_xyz_m: [0, 0, 3]}\n", "kinematics.camera_xyz_m"},
    {"kinematics: {neck_rpy_rad: 0.1}\n", "kinematics.neck_rpy_rad"},
    {"observer: {own_robot_id: 9}\n", "observer.own_robot_id"},  // not a received robot
    {"observer: {own_robot_id: 2}\n", "observer.own_robot_id"},  // one to identify
};
INSTANTIATE_TEST_SUITE_P(Table, BrokenConfig, ::testing::ValuesIn(kBroken));

TEST(CheckConfigFile, MissingFile) {
  const std::string err = check_config_file("/nonexistent/twinsight.yaml");
  EXPECT_NE(err.find("/nonexistent/twinsight.yaml"), std::string::npos) << err;
}

// ---- reload planning -------------------------------------------------------------

const char* const kRunning =
    "source: {uri: 'gst:videotestsrc ! appsink'}\n"
    "logging: {level: info, status_period_s: 5}\n"
    "pipeline: {queue_capacity_frames: 2}\n";

TEST(PlanReload, TunableChangeIsApplied) {
  const AppConfig running = load_app_config_text(kRunning, "a.yaml");
  const ReloadPlan p = plan_reload(running,
                                   "source: {uri: 'gst:videotestsrc ! appsink'}\n"
                                   "logging: {level: debug, status_period_s: 0.5}\n"
                                   "pipeline: {queue_capacity_frames: 2}\n",
                                   "a.yaml");
  ASSERT_EQ(p.outcome, ReloadPlan::Outcome::kApply) << p.error;
  EXPECT_TRUE(p.needs_restart.empty());
  ASSERT_EQ(p.changed.size(), 2U);
  EXPECT_EQ(p.changed[0], "logging.level: info -> debug");
  EXPECT_EQ(p.changed[1], "logging.status_period_s: 5 -> 0.5");
  EXPECT_DOUBLE_EQ(p.config->logging.status_period_s, 0.5);
}

TEST(PlanReload, RestartOnlyKeysAreReportedAndKeepRunningValues) {
  const AppConfig running = load_app_config_text(kRunning, "a.yaml");
  const ReloadPlan p = plan_reload(running,
                                   "source: {uri: 'v4l2:/dev/video1', fps_hz: 60}\n"
                                   "logging: {level: warn, status_period_s: 5}\n"
                                   "pipeline: {queue_capacity_frames: 8, consume: oldest}\n",
                                   "a.yaml");
  ASSERT_EQ(p.outcome, ReloadPlan::Outcome::kApply) << p.error;
  EXPECT_EQ(p.needs_restart.size(), 3U);  // source.uri, source.fps_hz, queue capacity
  EXPECT_EQ(p.changed.size(), 2U);        // logging.level, pipeline.consume
  EXPECT_EQ(p.config->source.uri, "gst:videotestsrc ! appsink");
  EXPECT_EQ(p.config->source.fps_hz, 30);
  EXPECT_EQ(p.config->pipeline.queue_capacity_frames, 2);
  EXPECT_EQ(p.config->pipeline.consume, ConsumePolicy::kOldest);
  EXPECT_EQ(p.config->logging.level, "warn");
  // A second reload of the same file reports the restart keys again, applies nothing new.
  const ReloadPlan q = plan_reload(*p.config,
                                   "source: {uri: 'v4l2:/dev/video1', fps_hz: 60}\n"
                                   "logging: {level: warn, status_period_s: 5}\n"
                                   "pipeline: {queue_capacity_frames: 8, consume: oldest}\n",
                                   "a.yaml");
  EXPECT_EQ(q.changed.size(), 0U);
  EXPECT_EQ(q.needs_restart.size(), 3U);
}

TEST(PlanReload, BrokenFileIsRejected) {
  const AppConfig running = load_app_config_text(kRunning, "a.yaml");
  const ReloadPlan p = plan_reload(running, "logging: {level: shouting}\n", "a.yaml");
  EXPECT_EQ(p.outcome, ReloadPlan::Outcome::kRejected);
  EXPECT_EQ(p.config, nullptr);
  EXPECT_NE(p.error.find("logging.level"), std::string::npos) << p.error;
  const ReloadPlan q = plan_reload_file(running, "/nonexistent/a.yaml");
  EXPECT_EQ(q.outcome, ReloadPlan::Outcome::kRejected);
}

TEST(PlanReload, SameContentIsUnchanged) {
  const AppConfig running = load_app_config_text(kRunning, "a.yaml");
  EXPECT_EQ(plan_reload(running, kRunning, "a.yaml").outcome, ReloadPlan::Outcome::kUnchanged);
}

}  // namespace
}  // namespace twinsight::daemon
