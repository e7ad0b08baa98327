#include "twinsight/tools/cli.hpp"

#include <charconv>
#include <cstdio>
#include <ctime>
#include <exception>
#include <string_view>

namespace twinsight::tools {
namespace {

/// `text` as a whole integer in [min, max].
std::optional<int> whole_int(std::string_view text, int min, int max) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || v < min || v > max) return std::nullopt;
  return v;
}

}  // namespace

Command::Command(const std::string& description, const std::string& name, HelpFlags help)
    : CLI::App(description, name) {
  option_defaults()->always_capture_default();
  if (help == HelpFlags::kLongOnly) set_help_flag("--help", "Print this help message and exit");
  get_formatter()->column_width(32);
}

std::optional<int> Command::read(int argc, char** argv, const std::function<std::string()>& check) {
  try {
    parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    return usage_error(e.what());
  }
  if (check) {
    if (const std::string wrong = check(); !wrong.empty()) return usage_error(wrong);
  }
  return std::nullopt;
}

int Command::usage_error(const std::string& message) const {
  std::fprintf(stderr, "%s: %s\n%s", get_name().c_str(), message.c_str(), help().c_str());
  return kBadUsage;
}

int Command::run(int failure_code, const std::function<int()>& body) const {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", get_name().c_str(), e.what());
    return failure_code;
  }
}

CLI::Option* add_config_option(CLI::App& app, std::string& path, const std::string& what) {
  return app.add_option("--config", path, "twinsight YAML file: " + what)->type_name("FILE");
}

CLI::Option* add_size_option(CLI::App& app, const std::string& name, cv::Size& size,
                             cv::Size min, const std::string& description) {
  auto set = [&size, name, min](const std::string& v) {
    const auto x = v.find('x');
    const auto w = x == std::string::npos ? std::nullopt : whole_int(v.substr(0, x), min.width, 100000);
    const auto h = x == std::string::npos ? std::nullopt : whole_int(v.substr(x + 1), min.height, 100000);
    if (!w || !h) {
      throw CLI::ValidationError(name, "got '" + v + "', expected WxH (at least " +
                                           std::to_string(min.width) + "x" +
                                           std::to_string(min.height) + ")");
    }
    size = {*w, *h};
  };
  return app.add_option_function<std::string>(name, set, description)->type_name("WxH");
}

CLI::Option* add_int_pair_option(CLI::App& app, const std::string& name, int& first, int& second,
                                 const std::string& description) {
  auto set = [&first, &second, name](const std::string& v) {
    constexpr int kMin = std::numeric_limits<int>::min(), kMax = std::numeric_limits<int>::max();
    const auto colon = v.find(':');
    const auto a = colon == std::string::npos ? std::nullopt : whole_int(v.substr(0, colon), kMin, kMax);
    const auto b = colon == std::string::npos ? std::nullopt : whole_int(v.substr(colon + 1), kMin, kMax);
    if (!a || !b) throw CLI::ValidationError(name, "got '" + v + "', expected A:B (two integers)");
    first = *a;
    second = *b;
  };
  return app.add_option_function<std::string>(name, set, description)->type_name("A:B");
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

}  // namespace twinsight::tools
