#include "twinsight/daemon/options.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>

#include "twinsight/daemon/app_config.hpp"

namespace twinsight::daemon {
namespace {

constexpr const char* kFooter =
    "Signals: SIGTERM/SIGINT stop (exit 0); SIGHUP re-reads the config file.\n"
    "Exit codes: 0 clean stop, 2 bad command line, bad config or start-up failure.";

/// Seconds in (0, 1e7].
const CLI::Validator kRunForSeconds(
    [](const std::string& text) -> std::string {
      double v = 0.0;
      if (!CLI::detail::lexical_cast(text, v) || !(v > 0.0) || v > 1e7) {
        return "got '" + text + "', expected seconds in (0, 1e7]";
      }
      return {};
    },
    "in (0, 1e7]");

/// A whole number of frames in [1, 1e9].
const CLI::Validator kRunForFrames(
    [](const std::string& text) -> std::string {
      long long v = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, v);
      if (text.empty() || ec != std::errc() || ptr != end || v < 1 || v > 1'000'000'000) {
        return "got '" + text + "', expected frames in [1, 1e9]";
      }
      return {};
    },
    "in [1, 1e9]");

void add_options(CLI::App& app, DaemonOptions& o) {
  app.add_option("-c,--config", o.config_path,
                 std::string("config file (default: ") + kDefaultConfigPath +
                     " when it exists, otherwise the embedded default, a copy of "
                     "config/twinsight.yaml)")
      ->type_name("FILE");
  app.add_option("--check-config", o.check_path,
                 "validate FILE and exit: 0 valid (prints OK), 2 invalid")
      ->type_name("FILE");
  app.add_option("--log-level", o.log_level, "overrides logging.level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--run-for-s", o.run_for_s, "stop cleanly after SECONDS (demos, tests)")
      ->type_name("SECONDS")
      ->check(kRunForSeconds);
  app.add_option("--run-for-frames", o.run_for_frames,
                 "stop cleanly once the pipeline has processed N frames (tests that must not "
                 "depend on the machine's speed, e.g. under TSan)")
      ->type_name("N")
      ->check(kRunForFrames);
}

}  // namespace

ParsedOptions parse_daemon_options(int argc, char** argv) {
  ParsedOptions p;
  CLI::App app{"twinsightd: sees the team's robots, tells which is which, multicasts their poses",
               "twinsightd"};
  app.footer(kFooter);
  add_options(app, p.options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    p.outcome = ParseOutcome::kExit;
    return p;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "twinsightd: %s\n\n%s", e.what(), app.help().c_str());
    p.outcome = ParseOutcome::kExit;
    p.exit_code = 2;
    return p;
  }
  p.options.config_given = app.count("--config") > 0;
  return p;
}

}  // namespace twinsight::daemon
