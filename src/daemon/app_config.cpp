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

LoggingConfig parse_logging_config(const config::Map& m) {
  LoggingConfig c;
  m.read_choice("level", c.level, {"trace", "debug", "info", "warn", "error", "critical", "off"});
  m.read("status_period_s", c.status_period_s, 0.05, 3600.0);
  m.read("latency_histogram_path", c.latency_histogram_path);
  m.finish();
  return c;
}

PipelineConfig parse_pipeline_config(const config::Map& m) {
  PipelineConfig c;
  m.read("queue_capacity_frames", c.queue_capacity_frames, 1, 64);
  std::string consume = "newest";
  m.read_choice("consume", consume, {"oldest", "newest"});
  c.consume = consume == "oldest" ? ConsumePolicy::kOldest : ConsumePolicy::kNewest;
  m.read("watchdog_stall_s", c.watchdog_stall_s, 0.1, 600.0);
  m.finish();
  return c;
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
  AppConfig c;
#define TWINSIGHT_APP_PARSE(key, Type, parse) c.key = parse(root.map(#key));
  TWINSIGHT_APP_SECTIONS(TWINSIGHT_APP_PARSE)
#undef TWINSIGHT_APP_PARSE
  root.finish();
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
  // The lead adds e.g. "network.port", "pose_output.group", "pose_output.port".
  // Models and calibration are loaded once; sockets are bound once.
  static const std::vector<std::string> keys = {
      "source",           "pipeline.queue_capacity_frames", "detector.model_path",
      "heading",          "camera.calibration_file",        "heading_receiver",
      "pose_output",      "identifier.robot_ids",           "observer",
      "live_view",        "recording"};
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
