#include "twinsight/daemon/app_config.hpp"

#include <fstream>
#include <set>
#include <sstream>

namespace twinsight::daemon {
namespace {

std::string dump(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "(absent)";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Leaf-level differences between two documents, as "path: old -> new".
void diff(const YAML::Node& a, const YAML::Node& b, const std::string& path,
          std::vector<std::pair<std::string, std::string>>& out) {
  // (Missing keys give invalid nodes: check IsDefined() before anything else.)
  if (a.IsDefined() && b.IsDefined() && a.IsMap() && b.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : a) keys.insert(kv.first.as<std::string>());
    for (const auto& kv : b) keys.insert(kv.first.as<std::string>());
    for (const std::string& k : keys) diff(a[k], b[k], join(path, k), out);
    return;
  }
  const std::string da = dump(a);
  const std::string db = dump(b);
  if (da != db) out.emplace_back(path, da + " -> " + db);
}

bool under(const std::string& path, const std::string& prefix) {
  return path == prefix || (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 &&
                            path[prefix.size()] == '.');
}

std::vector<std::string> split(const std::string& dotted) {
  std::vector<std::string> parts;
  std::stringstream ss(dotted);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  return parts;
}

/// Sets `root` at `dotted` to a copy of `old_root` at the same path (removing it when absent).
void restore(YAML::Node root, const YAML::Node& old_root, const std::string& dotted) {
  const std::vector<std::string> parts = split(dotted);
  YAML::Node old_val = old_root;
  for (const std::string& p : parts) {
    if (!old_val.IsDefined() || !old_val.IsMap()) {
      old_val = YAML::Node(YAML::NodeType::Undefined);
      break;
    }
    old_val.reset(old_val[p]);
  }
  YAML::Node n = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!n[parts[i]].IsDefined() || !n[parts[i]].IsMap()) n[parts[i]] = YAML::Node(YAML::NodeType::Map);
    n.reset(n[parts[i]]);
  }
  if (old_val.IsDefined() && !old_val.IsNull()) {
    n[parts.back()] = YAML::Clone(old_val);
  } else if (n.IsMap()) {
    n.remove(parts.back());
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

namespace {
const config::Choices<ConsumePolicy> kConsumePolicies = {{"oldest", ConsumePolicy::kOldest},
                                                         {"newest", ConsumePolicy::kNewest}};
}  // namespace

const config::Section<LoggingConfig>& logging_config_schema() {
  using L = LoggingConfig;
  static const auto s =
      config::Section<L>()
          .text_choice("level", &L::level,
                       {"trace", "debug", "info", "warn", "error", "critical", "off"},
                       "--log-level wins")
          .number("status_period_s", &L::status_period_s, 0.05, 3600.0, "s",
                  "period of the one-line status log and systemd STATUS=")
          .text("latency_histogram_path", &L::latency_histogram_path,
                "at exit: capture-to-output latency histogram as CSV (0.1 ms bins); \"\" = off");
  return s;
}

LoggingConfig parse_logging_config(const config::Map& m) {
  return logging_config_schema().parse(m);
}

const config::Section<PipelineConfig>& pipeline_config_schema() {
  using P = PipelineConfig;
  static const auto s =
      config::Section<P>()
          .number("queue_capacity_frames", &P::queue_capacity_frames, 1, 64, "frames",
                  "frame queue length; newest frame wins", config::Restart::kRestart)
          .choice("consume", &P::consume, kConsumePolicies,
                  "oldest (in order) or newest (skip to the newest queued frame)")
          .number("watchdog_stall_s", &P::watchdog_stall_s, 0.1, 600.0, "s",
                  "one frame taking longer withholds the systemd WATCHDOG=1");
  return s;
}

PipelineConfig parse_pipeline_config(const config::Map& m) {
  return pipeline_config_schema().parse(m);
}

namespace {

/// The sections from source to team.
void add_capture_sections(config::Section<AppConfig>& s) {
  using A = AppConfig;
  constexpr config::Restart kRestart = config::Restart::kRestart;
  s.section("source", &A::source, io::source_config_schema(), "the whole section", kRestart)
      .section("logging", &A::logging, logging_config_schema(), "")
      .section("pipeline", &A::pipeline, pipeline_config_schema(), "")
      .section("detector", &A::detector, detect::detector_config_schema(),
               "HOG-feature AdaBoost cascade (docs/detector.md)")
      .section("size_gate", &A::size_gate, detect::size_gate_config_schema(),
               "size plausibility from the camera pose (detect/size_gate.hpp, docs/detector.md)")
      .section("heading", &A::heading, pipeline::heading_stage_config_schema(),
               "heading SVM (docs/heading_foot_geometry.md)", kRestart)
      .section("foot", &A::foot, foot::foot_config_schema(),
               "field-green segmentation and foot scan")
      .section("team", &A::team, team::team_config_schema(),
               "team colour marker on the upper arms (team/marker.hpp, docs/identification.md "
               "\"Team marker\")");
}

/// The sections from camera to recording.
void add_world_sections(config::Section<AppConfig>& s) {
  using A = AppConfig;
  constexpr config::Restart kRestart = config::Restart::kRestart;
  s.section("camera", &A::camera, geometry::camera_config_schema(),
            "the observer's camera (here: the sim scenario's camera)")
      .section("tracker", &A::tracker, track::tracker_config_schema(),
               "Kalman + Hungarian tracklets (docs/tracking.md)")
      .section("identifier", &A::identifier, ident::identifier_config_schema(),
               "heading matching (docs/identification.md)")
      .section("heading_store", &A::heading_store, net::heading_store_config_schema(),
               "received headings per robot (docs/nimbro.md)")
      .section("heading_receiver", &A::heading_receiver, net::heading_receiver_config_schema(),
               "NimbRo topic transport v1 input (UDP)", kRestart)
      .section("observer", &A::observer, net::observer_config_schema(),
               "the observer's own state (docs/observer_state.md)", kRestart)
      .section("kinematics", &A::kinematics, geometry::kinematic_chain_config_schema(),
               "camera chain trunk -> neck_yaw -> head_pitch -> camera (igus Humanoid Open "
               "Platform URDF)")
      .section("pose_output", &A::pose_output, pose::pose_output_config_schema(),
               "fused poses, UDP multicast (docs/pose_packet.md)", kRestart)
      .section("live_view", &A::live_view, liveview::live_view_config_schema(),
               "annotated MJPEG view over HTTP (docs/live_view.md)", kRestart)
      .section("recording", &A::recording, record::recording_config_schema(),
               "record frames + heading datagrams (docs/recording.md)", kRestart);
}

constexpr const char* kReferenceHeader[] = {
    "twinsight daemon configuration, generated from the config schema (every key with its",
    "default): regenerate with  twinsight check-config --print-reference > config/twinsight.yaml",
    "Validate with  twinsightd --check-config FILE  or  twinsight check-config FILE...",
    "This file is the daemon's embedded default (the synthetic demo: sim:crossing with its",
    "three robots). Every key is optional; a key left out takes the same value as here.",
    "Unknown keys, wrong types and out-of-range values are rejected with the key path.",
    "SIGHUP re-reads the file: tunables apply from the next frame; keys and sections marked",
    "[restart] are reported as \"needs restart\" and keep their running value.",
};

}  // namespace

const config::Section<AppConfig>& app_config_schema() {
  static const auto s = [] {
    config::Section<AppConfig> s;
    add_capture_sections(s);
    add_world_sections(s);
    return s;
  }();
  return s;
}

std::string reference_config_text() {
  config::Writer w;
  for (const char* line : kReferenceHeader) w.comment(0, line);
  const AppConfig defaults;
  for (const auto& e : app_config_schema().entries()) {
    w.blank();
    e.write(defaults, w, 0);
  }
  return w.text();
}

namespace {
/// observer.own_robot_id must name a robot the heading receiver accepts, and not one the
/// identifier looks for (the observer never sees itself).
void check_own_robot_id(const AppConfig& c, const config::Map& root) {
  const int id = c.observer.own_robot_id;
  if (id < 0) return;
  bool received = false;
  for (const net::RobotEndpoint& r : c.heading_receiver.robots) received |= r.id == id;
  if (!received) root.map("observer").fail("own_robot_id", "an id of heading_receiver.robots");
  for (int r : c.identifier.robot_ids) {
    if (r == id) {
      root.map("observer").fail("own_robot_id", "an id not in identifier.robot_ids");
    }
  }
}
}  // namespace

AppConfig parse_app_config(const config::Map& root) {
  AppConfig c = app_config_schema().parse(root);
  check_own_robot_id(c, root);
  c.file = root.file();
  return c;
}

AppConfig load_app_config_text(const std::string& text, const std::string& name) {
  AppConfig c = parse_app_config(config::Map::load_string(text, name));
  c.document_yaml = text;
  return c;
}

AppConfig load_app_config(const std::string& path) {
  return load_app_config_text(read_text(path), path);
}

std::string check_config_file(const std::string& path) {
  try {
    (void)load_app_config(path);
    return {};
  } catch (const config::ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {  // yaml-cpp conversion errors and the like
    return path + ": " + e.what();
  }
}

const std::vector<std::string>& restart_only_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    app_config_schema().restart_paths("", out);
    return out;
  }();
  return keys;
}

ReloadPlan plan_reload(const AppConfig& running, const std::string& text, const std::string& name) {
  ReloadPlan plan;
  try {
    (void)load_app_config_text(text, name);  // validate the file as written
    const YAML::Node old_doc = YAML::Load(running.document_yaml);
    YAML::Node new_doc = YAML::Load(text);
    if (new_doc.IsNull()) new_doc = YAML::Node(YAML::NodeType::Map);
    std::vector<std::pair<std::string, std::string>> changes;
    diff(old_doc, new_doc, "", changes);
    std::set<std::string> restore_paths;
    for (const auto& [path, what] : changes) {
      bool restart = false;
      for (const std::string& k : restart_only_keys()) {
        if (under(path, k)) {
          restart = true;
          restore_paths.insert(k);
        }
      }
      (restart ? plan.needs_restart : plan.changed).push_back(path + ": " + what);
    }
    if (changes.empty()) {
      plan.outcome = ReloadPlan::Outcome::kUnchanged;
      return plan;
    }
    for (const std::string& k : restore_paths) restore(new_doc, old_doc, k);
    auto cfg = std::make_shared<AppConfig>(parse_app_config(config::Map(new_doc, name, "")));
    cfg->document_yaml = YAML::Dump(new_doc);
    plan.config = std::move(cfg);
    plan.outcome = ReloadPlan::Outcome::kApply;
  } catch (const std::exception& e) {
    plan = ReloadPlan{};
    plan.outcome = ReloadPlan::Outcome::kRejected;
    plan.error = e.what();
  }
  return plan;
}

ReloadPlan plan_reload_file(const AppConfig& running, const std::string& path) {
  std::string text;
  try {
    text = read_text(path);
  } catch (const std::exception& e) {
    ReloadPlan plan;
    plan.error = e.what();
    return plan;
  }
  return plan_reload(running, text, path);
}

}  // namespace twinsight::daemon
