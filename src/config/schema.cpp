#include "twinsight/config/schema.hpp"

#include <array>
#include <charconv>
#include <sstream>

namespace twinsight::config {
namespace {

template <typename F>
std::string shortest(F v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

/// Plain scalars YAML would read as something else than this string.
bool needs_quotes(const std::string& v) {
  if (v.empty()) return true;
  if (v.front() == ' ' || v.back() == ' ') return true;
  static const char* const kWords[] = {"true", "false", "yes", "no", "on", "off",
                                       "null", "~",    "True", "False", "Null", "NULL"};
  for (const char* w : kWords) {
    if (v == w) return true;
  }
  if (v.find_first_of(":#{}[],&*!|>'\"%@`") != std::string::npos) return true;
  if (v.front() == '-' || v.front() == '?') return true;
  double d = 0.0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), d);
  return r.ec == std::errc() && r.ptr == v.data() + v.size();
}

}  // namespace

std::string format_value(double v) { return shortest(v); }
std::string format_value(float v) { return shortest(v); }
std::string format_value(int v) { return std::to_string(v); }
std::string format_value(bool v) { return v ? "true" : "false"; }

std::string format_value(const std::string& v) {
  if (!needs_quotes(v)) return v;
  std::string out = "\"";
  for (const char ch : v) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string format_value(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_value(v[i]);
  return out + "]";
}

void read_choice(const Map& m, const std::string& key, std::string& out,
                 const std::vector<std::string>& allowed) {
  std::string v = out;
  m.read(key, v);
  std::string list;
  for (const std::string& a : allowed) {
    if (v == a) {
      out = v;
      return;
    }
    list += (list.empty() ? "" : ", ") + a;
  }
  m.fail(key, "one of: " + list);
}

template <typename T>
std::string bracketed(T min, T max) {
  std::ostringstream s;
  s << "[" << min << ", " << max << "]";
  return s.str();
}

std::string range_text(double min, double max) { return bracketed(min, max); }
std::string range_text(int min, int max) { return bracketed(min, max); }

std::string describe(Restart restart, const std::string& doc, const std::string& unit,
                     const std::string& range) {
  std::string body;
  for (const std::string* part : {&doc, &unit, &range}) {
    if (!part->empty()) body += (body.empty() ? "" : ", ") + *part;
  }
  if (restart == Restart::kLive) return body;
  return body.empty() ? "[restart]" : "[restart] " + body;
}

std::string flow_mapping(const std::vector<std::pair<std::string, std::string>>& kv) {
  std::string out = "{";
  for (std::size_t i = 0; i < kv.size(); ++i) {
    out += (i ? ", " : "") + kv[i].first + ": " + kv[i].second;
  }
  return out + "}";
}

void Writer::entry(int depth, const std::string& key, const std::string& value,
                   const std::string& comment) {
  std::string line(static_cast<std::size_t>(depth) * 2, ' ');
  line += key + ":";
  if (!value.empty()) line += " " + value;
  if (!comment.empty()) {
    line += line.size() < kCommentColumn ? std::string(kCommentColumn - line.size(), ' ') : " ";
    line += "# " + comment;
  }
  text_ += line + "\n";
}

void Writer::comment(int depth, const std::string& text) {
  text_ += std::string(static_cast<std::size_t>(depth) * 2, ' ') + "# " + text + "\n";
}

void Writer::item(int depth, const std::string& flow) {
  text_ += std::string(static_cast<std::size_t>(depth) * 2, ' ') + "- " + flow + "\n";
}

void Writer::blank() { text_ += "\n"; }

}  // namespace twinsight::config
