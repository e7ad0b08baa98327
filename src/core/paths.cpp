#include "twinsight/core/paths.hpp"

#include <cstdlib>
#include <filesystem>

namespace twinsight {
namespace fs = std::filesystem;

DataLayout find_data_layout(const DataLookup& in) {
  std::error_code ec;
  auto installed_at = [](const fs::path& share) {
    return DataLayout{share.string(), (share / "scenarios").string(), true};
  };
  if (!in.env_data_dir.empty()) return installed_at(fs::path(in.env_data_dir));
  if (!in.exe_path.empty()) {
    const fs::path share =
        fs::path(in.exe_path).parent_path().parent_path() / "share" / "twinsight";
    if (fs::is_directory(share, ec)) return installed_at(share);
  }
  if (!in.source_dir.empty()) {
    const fs::path src(in.source_dir);
    if (fs::is_directory(src / "data", ec)) {
      return DataLayout{(src / "data").string(), (src / "config" / "scenarios").string(), false};
    }
  }
  return installed_at(fs::path(in.install_dir));
}

const DataLayout& data_layout() {
  static const DataLayout layout = [] {
    DataLookup in;
    if (const char* env = std::getenv("TWINSIGHT_DATA_DIR")) in.env_data_dir = env;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) in.exe_path = exe.string();
    in.source_dir = TWINSIGHT_SOURCE_DIR;
    in.install_dir = TWINSIGHT_DATA_DIR;
    return find_data_layout(in);
  }();
  return layout;
}

std::string resolve_data_path(const std::string& rel) {
  std::error_code ec;
  if (rel.empty()) return rel;
  if (fs::path(rel).is_absolute() || fs::exists(rel, ec)) return rel;
  std::string tail = rel;
  if (tail.rfind("data/", 0) == 0) tail = tail.substr(5);
  return (fs::path(data_layout().data_dir) / tail).string();
}

}  // namespace twinsight
