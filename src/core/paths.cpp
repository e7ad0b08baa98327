#include "twinsight/core/paths.hpp"

#include <filesystem>

namespace twinsight {

std::string resolve_data_path(const std::string& rel) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (rel.empty()) return rel;
  if (fs::path(rel).is_absolute() || fs::exists(rel, ec)) return rel;
  std::string tail = rel;
  if (tail.rfind("data/", 0) == 0) tail = tail.substr(5);
  const fs::path installed = fs::path(TWINSIGHT_DATA_DIR) / tail;
  if (fs::exists(installed, ec)) return installed.string();
  return (fs::path(TWINSIGHT_SOURCE_DIR) / "data" / tail).string();
}

}  // namespace twinsight
