// The argument reader of the `twinsight` subcommands (argv[0] = the
// subcommand's name). read_args() is the loop every subcommand runs; its
// handler reads the current argument's value, checked:
//   const CommandInfo command{"twinsight eval", usage};
//   const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
//     if (a.is("--seq")) seqs.push_back(a.value());
//     else if (a.is("--frames")) frames = a.integer(-1, 1000000);
//     else if (a.is("--json")) json = true;
//     else return false;  // not taken: "unknown argument"
//     return true;
//   });
//   if (read != ArgsRead::kRun) return exit_code(read);  // after --help or a bad argument
// Every error is an ArgError, whose message names the flag and the value:
//   "--frames needs a value"
//   "--frames: expected an integer in [-1, 1000000], got 'ten'"
//   "--speed: got 'fast', expected realtime or max"
//   "unknown argument '--frobnicate'"
// A value is the next argument whatever it looks like ("--seed -1" works).
// Thread-compatible; argv must outlive the reader.
#pragma once
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace twinsight::tools {

/// A bad command line; what() is the message for the user.
class ArgError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// `text` as a whole integer in [min, max] (an optional sign, decimal digits);
/// else ArgError "FLAG: expected an integer in [min, max], got 'text'".
std::int64_t parse_integer(std::string_view flag, std::string_view text, std::int64_t min,
                           std::int64_t max);
/// The same for an unsigned integer in [min, max].
std::uint64_t parse_unsigned(std::string_view flag, std::string_view text, std::uint64_t min,
                             std::uint64_t max);
/// `text` as a whole finite decimal number in [min, max]; else ArgError
/// "FLAG: expected a number in [min, max], got 'text'".
double parse_real(std::string_view flag, std::string_view text, double min, double max);

class ArgReader {
 public:
  ArgReader(int argc, char** argv) : argc_(argc), argv_(argv) {}

  /// Moves to the next argument; false after the last one.
  bool next();
  /// The current argument (a flag, or a positional argument).
  [[nodiscard]] const std::string& arg() const { return arg_; }
  /// The current argument is `flag`.
  [[nodiscard]] bool is(std::string_view flag) const { return arg_ == flag; }
  /// The current argument starts with '-'.
  [[nodiscard]] bool is_flag() const { return !arg_.empty() && arg_[0] == '-'; }

  /// Consumes the argument after the current flag as its value; ArgError
  /// "FLAG needs a value" when there is none.
  std::string value();
  /// A flag taking several values ("--image A.png B.png"): value(), then every following
  /// argument up to the next one starting with '-' (a file named "-x" can come first only).
  std::vector<std::string> values();
  /// A flag with an optional value ("--eval" or "--eval LABELS.csv"): the next argument
  /// when there is one that does not start with '-', else nothing (none consumed).
  std::optional<std::string> optional_value();
  /// value() as an integer of type T in [min, max] (parse_integer / parse_unsigned).
  template <std::integral T>
  T integer(T min = std::numeric_limits<T>::min(), T max = std::numeric_limits<T>::max()) {
    const std::string v = value();
    if constexpr (std::is_signed_v<T>) {
      return static_cast<T>(parse_integer(arg_, v, min, max));
    } else {
      return static_cast<T>(parse_unsigned(arg_, v, min, max));
    }
  }
  /// value() as a finite number in [min, max] (parse_real).
  double real(double min = std::numeric_limits<double>::lowest(),
              double max = std::numeric_limits<double>::max());
  /// value(), which must be one of `allowed`; else ArgError
  /// "FLAG: got 'v', expected a, b or c".
  std::string choice(std::initializer_list<std::string_view> allowed);

  /// Throws ArgError "unknown argument 'ARG'".
  [[noreturn]] void unknown() const;
  /// Throws ArgError "FLAG: got 'value', expected EXPECTED" (for checks of the caller).
  [[noreturn]] void bad_value(std::string_view value, std::string_view expected) const;

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
  std::string arg_;
};

/// Prints a command's usage text to `out`.
using UsageFn = void (*)(std::FILE* out);

/// The arguments a command takes for help.
enum class HelpFlags : std::uint8_t {
  kLongAndShort,  ///< --help and -h.
  kLongOnly,      ///< --help only.
};

/// A subcommand, for read_args() and usage_error().
struct CommandInfo {
  const char* name;  ///< Prefix of its messages, e.g. "twinsight eval".
  UsageFn usage;
  HelpFlags help = HelpFlags::kLongAndShort;
};

enum class ArgsRead : std::uint8_t {
  kRun,       ///< Every argument was read: run the command.
  kHelp,      ///< A help flag: the usage is on stdout.
  kBadUsage,  ///< An ArgError: "NAME: message" and the usage are on stderr.
};
/// The exit code of a command that stops after read_args(): 0 (kRun, kHelp) or 2.
int exit_code(ArgsRead r);

/// Reads the command line: at each argument a help flag stops with kHelp, else
/// `on_arg` handles it (ArgReader::value() etc.) and returns true, or returns
/// false for an argument it does not take ("unknown argument"). An ArgError
/// (from on_arg or the reader) stops with kBadUsage.
ArgsRead read_args(int argc, char** argv, const CommandInfo& command,
                   const std::function<bool(ArgReader&)>& on_arg);

/// Prints "NAME: message" and the usage on stderr; returns 2 (an exit code).
int usage_error(const CommandInfo& command, const std::string& message);

}  // namespace twinsight::tools
