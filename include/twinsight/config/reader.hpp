// Validating YAML reader shared by every component's config parser.
//
// Each component owns one config struct with defaults and one parse function
//   FooConfig parse_foo_config(const config::Map& m);
// that reads its keys through a Map and calls m.finish() at the end, which
// rejects every key it did not read. Every error is a ConfigError whose
// message names the file, the key path, the value and what was expected:
//   "twinsight.yaml: tracker.max_distance_px: got '-3', expected a number in [0, 10000]"
// Thread-compatible.
#pragma once
#include <initializer_list>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace twinsight::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A YAML mapping being read. Copies share the record of which keys were read.
class Map {
 public:
  /// Wraps `node` (must be a mapping or null) found at `path` in `file`.
  Map(YAML::Node node, std::string file, std::string path);

  /// Parses a whole file; throws ConfigError naming the file (and line) on failure.
  static Map load_file(const std::string& file_path);
  /// Parses YAML text; `name` stands for the file in messages.
  static Map load_string(const std::string& text, const std::string& name);

  [[nodiscard]] bool has(const std::string& key) const;

  // Optional scalars: when the key is present, `out` is overwritten after
  // validation; when absent, `out` keeps its default.
  void read(const std::string& key, double& out, double min, double max) const;
  void read(const std::string& key, float& out, float min, float max) const;
  void read(const std::string& key, int& out, int min, int max) const;
  void read(const std::string& key, bool& out) const;
  void read(const std::string& key, std::string& out) const;
  /// String restricted to `allowed`.
  void read_choice(const std::string& key, std::string& out,
                   std::initializer_list<const char*> allowed) const;
  /// A sequence of numbers; `size` 0 = any length.
  void read(const std::string& key, std::vector<double>& out, std::size_t size, double min,
            double max) const;
  void read(const std::string& key, std::vector<std::string>& out) const;

  /// Sub-mapping; an absent key gives an empty map (all defaults).
  [[nodiscard]] Map map(const std::string& key) const;
  /// Sequence of mappings (e.g. robots:), each a Map with path "key[i]".
  [[nodiscard]] std::vector<Map> list(const std::string& key) const;

  /// Throws for every key present in the mapping that no read()/map() touched.
  void finish() const;

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// "file: path.key" for messages.
  [[nodiscard]] std::string where(const std::string& key) const;
  /// Throws ConfigError "file: path.key: got 'value', expected <expected>".
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

 private:
  [[nodiscard]] YAML::Node get(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> seen_;
};

}  // namespace twinsight::config
