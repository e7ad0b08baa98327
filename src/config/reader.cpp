#include "twinsight/config/reader.hpp"

#include "twinsight/config/schema.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace twinsight::config {
namespace {

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a sequence";
  return "a mapping";
}

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace

Map::Map(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      seen_(std::make_shared<std::set<std::string>>()) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(file_ + ": " + (path_.empty() ? "<top level>" : path_) + ": got " +
                      show(node_) + ", expected a mapping");
  }
}

Map Map::load_file(const std::string& file_path) {
  std::ifstream in(file_path);
  if (!in) throw ConfigError(file_path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_string(ss.str(), file_path);
}

Map Map::load_string(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return Map(root, name, "");
}

bool Map::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node Map::get(const std::string& key) const {
  seen_->insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

std::string Map::where(const std::string& key) const {
  return file_ + ": " + join_path(path_, key);
}

void Map::fail(const std::string& key, const std::string& expected) const {
  const YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  throw ConfigError(where(key) + ": got '" + show(n) + "', expected " + expected);
}

void Map::read(const std::string& key, double& out, double min, double max) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return;
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    fail(key, "a number in " + range_text(min, max));
  }
  if (v < min || v > max) fail(key, "a number in " + range_text(min, max));
  out = v;
}

void Map::read(const std::string& key, float& out, float min, float max) const {
  double v = out;
  read(key, v, static_cast<double>(min), static_cast<double>(max));
  out = static_cast<float>(v);
}

void Map::read(const std::string& key, int& out, int min, int max) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return;
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
    fail(key, "an integer in " + range_text(min, max));
  }
  if (v < min || v > max) fail(key, "an integer in " + range_text(min, max));
  out = static_cast<int>(v);
}

void Map::read(const std::string& key, bool& out) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key, "true or false");
  out = v;
}

void Map::read(const std::string& key, std::string& out) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsScalar()) fail(key, "a string");
  out = n.Scalar();
}

void Map::read_choice(const std::string& key, std::string& out,
                      std::initializer_list<const char*> allowed) const {
  config::read_choice(*this, key, out, std::vector<std::string>(allowed.begin(), allowed.end()));
}

void Map::read(const std::string& key, std::vector<double>& out, std::size_t size, double min,
               double max) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return;
  const std::string expected = (size ? "a sequence of " + std::to_string(size) : std::string("a sequence of")) +
                               " numbers in " + range_text(min, max);
  if (!n.IsSequence() || (size != 0 && n.size() != size)) fail(key, expected);
  std::vector<double> v;
  for (const auto& e : n) {
    double x = 0.0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, x) || !std::isfinite(x) || x < min ||
        x > max) {
      fail(key, expected);
    }
    v.push_back(x);
  }
  out = std::move(v);
}

void Map::read(const std::string& key, std::vector<std::string>& out) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsSequence()) fail(key, "a sequence of strings");
  std::vector<std::string> v;
  for (const auto& e : n) {
    if (!e.IsScalar()) fail(key, "a sequence of strings");
    v.push_back(e.Scalar());
  }
  out = std::move(v);
}

Map Map::map(const std::string& key) const {
  const YAML::Node n = get(key);
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) fail(key, "a mapping");
  return Map(n.IsDefined() ? n : YAML::Node(YAML::NodeType::Null), file_, join_path(path_, key));
}

std::vector<Map> Map::list(const std::string& key) const {
  const YAML::Node n = get(key);
  std::vector<Map> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "a sequence of mappings");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = join_path(path_, key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      throw ConfigError(file_ + ": " + p + ": got '" + show(n[i]) + "', expected a mapping");
    }
    out.emplace_back(n[i], file_, p);
  }
  return out;
}

void Map::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    // A sequence, mapping or null as a key ("[a]: 1", "~: 1") is no key of ours; as<string>()
    // would throw YAML::BadConversion, which is not the documented ConfigError.
    if (!kv.first.IsScalar()) {
      throw ConfigError(file_ + ": " + (path_.empty() ? "<top level>" : path_) + ": got " +
                        show(kv.first) + " as a key, expected a plain key");
    }
    const std::string k = kv.first.Scalar();
    if (!seen_->count(k)) {
      throw ConfigError(file_ + ": " + join_path(path_, k) + ": unknown key");
    }
  }
}

}  // namespace twinsight::config
