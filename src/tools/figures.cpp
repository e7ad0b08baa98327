#include "twinsight/tools/figures.hpp"

#include <cstdio>

namespace twinsight::tools {

void print_json(const nlohmann::ordered_json& j) { std::printf("%s\n", j.dump(2).c_str()); }

void Figures::add(const std::string& key, long long value) {
  figures_.push_back({key, std::to_string(value), value});
}

void Figures::add(const std::string& key, double value, const char* format) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  figures_.push_back({key, text, value});
}

void Figures::print_text() const {
  for (const Figure& f : figures_) std::printf("%s %s\n", f.key.c_str(), f.text.c_str());
}

nlohmann::ordered_json Figures::json() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const Figure& f : figures_) j[f.key] = f.value;
  return j;
}

}  // namespace twinsight::tools
