// Locating shipped data files (models, calibration, robot model).
// Thread-compatible.
#pragma once
#include <string>

namespace twinsight {

/// Resolves a path relative to the data folder: an absolute path or one that
/// exists relative to the working directory is returned as is; otherwise
/// <install prefix>/share/twinsight/<rel> when installed, else
/// <source dir>/data/<rel> (a build tree). `rel` may start with "data/".
std::string resolve_data_path(const std::string& rel);

}  // namespace twinsight
