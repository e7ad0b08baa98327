// The command line of the `twinsight` subcommands, with CLI11: each subcommand
// fills an options struct from a CLI::App whose --help CLI11 generates (the
// defaults shown are the variables' values when the option is added).
//   Command app{"Scores the pipeline on sequences ...", "twinsight eval"};
//   app.add_option("--frames", opt.frames, "...")->check(CLI::Range(1, 1000000));
//   if (const auto rc = app.read(argc, argv)) return *rc;  // after --help or a bad line
//   return app.run(2, [&] { ...; return 0; });             // an exception: exit 2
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

/// The CLI11 app of `twinsight NAME`: `description` heads its generated --help, where
/// option defaults are shown.
class Command : public CLI::App {
 public:
  Command(const std::string& description, const std::string& name,
          HelpFlags help = HelpFlags::kLongAndShort);

  /// Parses argv (argv[0] = the subcommand's name), then `check` (empty: the command line
  /// is complete, else what is wrong with it). Nothing: run the command. Else the exit
  /// code: 0 after --help (the help on stdout), kBadUsage after a bad command line
  /// ("NAME: message" and the help on stderr).
  std::optional<int> read(int argc, char** argv, const std::function<std::string()>& check = {});

  /// A bad command line found after read(): "NAME: message" and the help on stderr;
  /// returns kBadUsage.
  int usage_error(const std::string& message) const;

  /// Runs `body` and returns its exit code; an exception prints "NAME: what()" on
  /// stderr and gives `failure_code`.
  int run(int failure_code, const std::function<int()>& body) const;
};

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
