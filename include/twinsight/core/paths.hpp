// Locating shipped data files (models, calibration, robot model, scenarios).
// Thread-safe (the layout is found once, on first use).
#pragma once
#include <string>

namespace twinsight {

/// Where the shipped data lives. Installed (a package, `cmake --install`): everything under
/// one share folder, data files at <share>/<rel>, scenarios at <share>/scenarios. Build tree:
/// <source dir>/data/<rel> and <source dir>/config/scenarios.
struct DataLayout {
  std::string data_dir;      ///< Holds models/, camera/, robot_model/.
  std::string scenario_dir;  ///< The named scenarios (*.yaml).
  bool installed = false;
};

/// What the layout is found from (data_layout() fills it from the running process).
struct DataLookup {
  std::string env_data_dir;  ///< $TWINSIGHT_DATA_DIR; "" when unset.
  std::string exe_path;      ///< The running executable (/proc/self/exe).
  std::string source_dir;    ///< The source tree the binary was built from.
  std::string install_dir;   ///< <install prefix>/share/twinsight of the build.
};

/// The layout, first match wins:
///   1. `env_data_dir` when set: installed layout rooted there (a relocated install);
///   2. <dir of exe>/../share/twinsight when it is a folder: an installed binary, whatever
///      the root it was installed or extracted into (/usr/bin -> /usr/share/twinsight);
///   3. <source_dir>/data when it is a folder: a binary in the build tree;
///   4. `install_dir` (a binary copied elsewhere; the files may still be missing).
/// An installed layout never refers to the source tree.
DataLayout find_data_layout(const DataLookup& in);

/// find_data_layout() of this process, computed once.
const DataLayout& data_layout();

/// Resolves a path relative to the data folder: an absolute path or one that exists
/// relative to the working directory is returned as is; otherwise data_layout().data_dir/<rel>.
/// `rel` may start with "data/" (as the config's defaults do).
std::string resolve_data_path(const std::string& rel);

}  // namespace twinsight
