// The command line of the `twinsight` subcommands, with CLI11: each subcommand
// fills an options struct from a CLI::App whose --help CLI11 generates (the
// defaults shown are the variables' values when the option is added).
//   CLI::App app = make_app("eval", "Scores the pipeline on sequences ...");
//   app.add_option("--frames", opt.frames, "...")->check(CLI::Range(1, 1000000));
//   if (const auto rc = parse(app, argc, argv)) return *rc;  // after --help or a bad line
// Bad command lines exit 2 with "twinsight NAME: MESSAGE" on stderr, the message
// CLI11's (it names the flag: "--frames: Value 0 not in range 1 to 1000000"),
// then the help. Thread-compatible; start-up only.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core/types.hpp>

namespace twinsight::tools {

/// The exit code of a bad command line.
inline constexpr int kBadUsage = 2;

/// Which help flags a subcommand takes.
enum class HelpFlags : std::uint8_t {
  kLongAndShort,  ///< --help and -h.
  kLongOnly,      ///< --help only.
};

/// The app of `twinsight NAME`: `description` heads its --help; option defaults are shown.
/// The app is configured in place (CLI::App can be neither copied nor moved).
void setup_app(CLI::App& app, HelpFlags help = HelpFlags::kLongAndShort);

/// Parses argv (argv[0] = the subcommand's name). Nothing: run the command. Else the
/// exit code: 0 after --help (the help on stdout), kBadUsage after a bad command line
/// ("NAME: message" and the help on stderr).
std::optional<int> parse(CLI::App& app, int argc, char** argv);

/// A bad command line found after parse(): "NAME: message" and the help on stderr;
/// returns kBadUsage.
int usage_error(const CLI::App& app, const std::string& message);

/// Runs `body` and returns its exit code; an exception prints "NAME: what()" on
/// stderr and gives `failure_code`.
int run_reporting(const CLI::App& app, int failure_code, const std::function<int()>& body);

/// `--config FILE`: a twinsight YAML file; `what` says which of its sections are read.
CLI::Option* add_config_option(CLI::App& app, std::string& path, const std::string& what);

/// `NAME WxH` (e.g. "640x480"), both at least `min` (and at most 100000); a value of
/// another form is rejected naming the flag.
CLI::Option* add_size_option(CLI::App& app, const std::string& name, cv::Size& size,
                             cv::Size min, const std::string& description);

/// "A:B" as two integers (e.g. "--frames 10:20"); else rejected naming the flag.
CLI::Option* add_int_pair_option(CLI::App& app, const std::string& name, int& first, int& second,
                                 const std::string& description);

/// CPU time of the calling thread, ms (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_ms();

}  // namespace twinsight::tools
