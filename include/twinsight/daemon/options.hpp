// twinsightd's command line (CLI11; `--help` is generated from the options below).
// Thread-compatible; parsed once on the main thread before anything starts.
#pragma once
#include <cstdint>
#include <string>

namespace twinsight::daemon {

/// What the command line asks for.
struct DaemonOptions {
  std::string config_path;           ///< empty: /etc/twinsight/twinsight.yaml or the embedded default
  bool config_given = false;         ///< --config was passed (or the default path exists)
  std::string check_path;            ///< --check-config FILE: validate and exit
  std::string log_level;             ///< empty: logging.level of the config
  double run_for_s = 0.0;            ///< > 0: stop cleanly after this many seconds
  std::uint64_t run_for_frames = 0;  ///< > 0: stop once this many frames are processed
};

/// The outcome of parsing: run the daemon, or exit at once with `exit_code`
/// (0 after --help, 2 after a bad command line: the message is printed already).
enum class ParseOutcome { kRun, kExit };

struct ParsedOptions {
  ParseOutcome outcome = ParseOutcome::kRun;
  int exit_code = 0;
  DaemonOptions options;
};

/// Parses argv; prints --help to stdout and errors (naming the option and value) to stderr.
ParsedOptions parse_daemon_options(int argc, char** argv);

}  // namespace twinsight::daemon
