#include "twinsight/tools/args.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace twinsight::tools {
namespace {

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// The digits of `text` without a leading '+' ('-' is left to from_chars).
std::string_view without_plus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
  return text;
}

std::string real_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

template <typename T>
bool whole(std::string_view text, T& out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}

[[noreturn]] void expected(std::string_view flag, std::string_view what, const std::string& min,
                           const std::string& max, std::string_view text) {
  throw ArgError(std::string(flag) + ": expected " + std::string(what) + " in [" + min + ", " +
                 max + "], got " + quoted(text));
}

template <typename T>
T parse_whole_number(std::string_view flag, std::string_view text, T min, T max) {
  T v = 0;
  if (!whole(without_plus(text), v) || v < min || v > max) {
    expected(flag, "an integer", std::to_string(min), std::to_string(max), text);
  }
  return v;
}

}  // namespace

std::int64_t parse_integer(std::string_view flag, std::string_view text, std::int64_t min,
                           std::int64_t max) {
  return parse_whole_number(flag, text, min, max);
}

std::uint64_t parse_unsigned(std::string_view flag, std::string_view text, std::uint64_t min,
                             std::uint64_t max) {
  return parse_whole_number(flag, text, min, max);
}

double parse_real(std::string_view flag, std::string_view text, double min, double max) {
  double v = 0.0;
  if (!whole(without_plus(text), v) || !std::isfinite(v) || v < min || v > max) {
    expected(flag, "a number", real_text(min), real_text(max), text);
  }
  return v;
}

bool ArgReader::next() {
  if (i_ + 1 >= argc_) return false;
  arg_ = argv_[++i_];
  return true;
}

std::string ArgReader::value() {
  if (i_ + 1 >= argc_) throw ArgError(arg_ + " needs a value");
  return argv_[++i_];
}

std::vector<std::string> ArgReader::values() {
  std::vector<std::string> out{value()};
  while (i_ + 1 < argc_ && argv_[i_ + 1][0] != '-') out.emplace_back(argv_[++i_]);
  return out;
}

std::optional<std::string> ArgReader::optional_value() {
  if (i_ + 1 >= argc_ || argv_[i_ + 1][0] == '-') return std::nullopt;
  return std::string(argv_[++i_]);
}

double ArgReader::real(double min, double max) {
  const std::string v = value();
  return parse_real(arg_, v, min, max);
}

std::string ArgReader::choice(std::initializer_list<std::string_view> allowed) {
  const std::string v = value();
  std::string list;
  std::size_t k = 0;
  for (const std::string_view a : allowed) {
    if (v == a) return v;
    list += k == 0 ? "" : (k + 1 == allowed.size() ? " or " : ", ");
    list += a;
    ++k;
  }
  bad_value(v, list);
}

void ArgReader::unknown() const { throw ArgError("unknown argument " + quoted(arg_)); }

void ArgReader::bad_value(std::string_view value, std::string_view expected) const {
  throw ArgError(arg_ + ": got " + quoted(value) + ", expected " + std::string(expected));
}

int exit_code(ArgsRead r) { return r == ArgsRead::kBadUsage ? 2 : 0; }

ArgsRead read_args(int argc, char** argv, const CommandInfo& command,
                   const std::function<bool(ArgReader&)>& on_arg) {
  ArgReader args(argc, argv);
  try {
    while (args.next()) {
      if (args.is("--help") || (command.help == HelpFlags::kLongAndShort && args.is("-h"))) {
        command.usage(stdout);
        return ArgsRead::kHelp;
      }
      if (!on_arg(args)) args.unknown();
    }
  } catch (const ArgError& e) {
    usage_error(command, e.what());
    return ArgsRead::kBadUsage;
  }
  return ArgsRead::kRun;
}

int usage_error(const CommandInfo& command, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", command.name, message.c_str());
  command.usage(stderr);
  return 2;
}

}  // namespace twinsight::tools
