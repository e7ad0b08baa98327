// Named figures a tool prints: as "key value" lines, each value in its own printf
// format, or (--json) as one JSON object with the same keys in the same order.
// Thread-compatible.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace twinsight::tools {

/// One JSON document on stdout (two-space indent, then a newline).
void print_json(const nlohmann::ordered_json& j);

class Figures {
 public:
  /// A count, printed "%lld".
  void add(const std::string& key, long long value);
  /// A number printed in `format` (e.g. "%.4f").
  void add(const std::string& key, double value, const char* format);
  /// Prints every figure as "key value\n" on stdout.
  void print_text() const;
  /// The figures as a JSON object.
  [[nodiscard]] nlohmann::ordered_json json() const;

 private:
  struct Figure {
    std::string key;
    std::string text;  ///< The value as printed.
    nlohmann::ordered_json value;
  };
  std::vector<Figure> figures_;
};

}  // namespace twinsight::tools
