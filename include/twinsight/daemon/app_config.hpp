// The daemon's whole configuration: one section per component, each described by
// that component's schema (config/schema.hpp), unknown keys rejected at every level.
//
// Adding a component's section is one line in TWINSIGHT_APP_SECTIONS below
// (plus its header include) and one in app_config_schema() (app_config.cpp).
// Keys that cannot change while running (devices, ports, buffer sizes fixed at
// start-up) are marked config::Restart::kRestart in the schemas; restart_only_keys()
// lists them. config/twinsight.yaml is reference_config_text(), committed.
//
// Plain data and pure functions; thread-compatible. A loaded AppConfig is
// shared read-only between threads as std::shared_ptr<const AppConfig>.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/detect/detector.hpp"
#include "twinsight/detect/size_gate.hpp"
#include "twinsight/foot/foot.hpp"
#include "twinsight/geometry/camera.hpp"
#include "twinsight/geometry/kinematics.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/io/source_config.hpp"
#include "twinsight/liveview/config.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/net/observer_receiver.hpp"
#include "twinsight/pipeline/frame_processor.hpp"
#include "twinsight/pose/pose_sender.hpp"
#include "twinsight/record/recording_config.hpp"
#include "twinsight/track/tracker.hpp"

namespace twinsight::daemon {

/// `logging:` section.
struct LoggingConfig {
  std::string level = "info";   ///< trace, debug, info, warn, error, critical, off.
  double status_period_s = 5.0; ///< Period of the one-line status log and STATUS=.
  /// Where the daemon writes its cumulative capture-to-output latency histogram (CSV,
  /// bin_lo_ms,bin_hi_ms,count) at exit; "" = not written.
  std::string latency_histogram_path;
};
LoggingConfig parse_logging_config(const config::Map& m);
const config::Section<LoggingConfig>& logging_config_schema();

enum class ConsumePolicy : std::uint8_t {
  kOldest,  ///< Process queued frames in order (drops only when the queue is full).
  kNewest,  ///< Skip to the newest queued frame (lowest latency; skipped frames count as drops).
};

/// `pipeline:` section.
struct PipelineConfig {
  int queue_capacity_frames = 2;   ///< Frame queue length (restart only).
  ConsumePolicy consume = ConsumePolicy::kNewest;
  double watchdog_stall_s = 5.0;   ///< One frame taking longer withholds WATCHDOG=1.
};
PipelineConfig parse_pipeline_config(const config::Map& m);
const config::Section<PipelineConfig>& pipeline_config_schema();

// X(yaml_key, Type): every section of the daemon's YAML file, one line
// each, in the order of config/twinsight.yaml.
#define TWINSIGHT_APP_SECTIONS(X)                                         \
  X(source, ::twinsight::io::SourceConfig) \
  X(logging, ::twinsight::daemon::LoggingConfig) \
  X(pipeline, ::twinsight::daemon::PipelineConfig) \
  X(detector, ::twinsight::detect::DetectorConfig) \
  X(size_gate, ::twinsight::detect::SizeGateConfig) \
  X(heading, ::twinsight::pipeline::HeadingStageConfig) \
  X(foot, ::twinsight::foot::FootConfig) \
  X(team, ::twinsight::team::TeamConfig) \
  X(camera, ::twinsight::geometry::CameraConfig) \
  X(tracker, ::twinsight::track::TrackerConfig) \
  X(identifier, ::twinsight::ident::IdentifierConfig) \
  X(heading_store, ::twinsight::net::HeadingStoreConfig) \
  X(heading_receiver, ::twinsight::net::HeadingReceiverConfig) \
  X(observer, ::twinsight::net::ObserverConfig) \
  X(kinematics, ::twinsight::geometry::KinematicChainConfig) \
  X(pose_output, ::twinsight::pose::PoseOutputConfig) \
  X(live_view, ::twinsight::liveview::LiveViewConfig) \
  X(recording, ::twinsight::record::RecordingConfig)

struct AppConfig {
#define TWINSIGHT_APP_MEMBER(key, Type) Type key;
  TWINSIGHT_APP_SECTIONS(TWINSIGHT_APP_MEMBER)
#undef TWINSIGHT_APP_MEMBER
  /// The processor's sections as one struct (detector .. identifier).
  [[nodiscard]] pipeline::ProcessorConfig processor() const {
    return {detector, size_gate, heading, foot, team, camera, tracker, identifier};
  }
  std::string file;           ///< Where it came from ("<embedded default>" for the built-in one).
  std::string document_yaml;  ///< The document as parsed (for reload diffs).
};

/// Every section's keys, in the order of config/twinsight.yaml.
const config::Section<AppConfig>& app_config_schema();
/// The reference file config/twinsight.yaml: every key at its default, with unit, range,
/// doc and [restart]. A default-constructed AppConfig is what this text parses to.
std::string reference_config_text();

/// Parses a whole document; throws config::ConfigError (file, key path, value, expected).
AppConfig parse_app_config(const config::Map& root);
/// Loads and parses a file; throws config::ConfigError.
AppConfig load_app_config(const std::string& path);
/// Parses YAML text; `name` stands for the file in messages. Throws config::ConfigError.
AppConfig load_app_config_text(const std::string& text, const std::string& name);

/// The built-in default (config/twinsight.yaml, compiled in).
const char* embedded_default_config();
/// Name used in messages for the embedded default.
inline constexpr const char* kEmbeddedConfigName = "<embedded default>";
/// /etc/twinsight/twinsight.yaml.
inline constexpr const char* kDefaultConfigPath = "/etc/twinsight/twinsight.yaml";

/// Validates a file. Empty string: valid; otherwise the error message.
std::string check_config_file(const std::string& path);

/// Dotted key paths (a whole section or one key) that take effect only at start-up.
const std::vector<std::string>& restart_only_keys();

/// What a reload would do with the file at `path`, given the running config.
struct ReloadPlan {
  enum class Outcome : std::uint8_t {
    kApply,      ///< `config` is the new snapshot (restart-only keys keep running values).
    kUnchanged,  ///< Same content: nothing to do.
    kRejected,   ///< Invalid file: `error` says why; keep running.
  };
  Outcome outcome = Outcome::kRejected;
  std::shared_ptr<const AppConfig> config;
  std::vector<std::string> changed;        ///< "key.path: old -> new", applied.
  std::vector<std::string> needs_restart;  ///< "key.path: old -> new", not applied.
  std::string error;
};
/// `text` is the new document (read by the caller), `name` its file name.
ReloadPlan plan_reload(const AppConfig& running, const std::string& text, const std::string& name);
/// Reads `path` and plans; an unreadable file is kRejected.
ReloadPlan plan_reload_file(const AppConfig& running, const std::string& path);

}  // namespace twinsight::daemon
