#include "twinsight/net/capture.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace twinsight::net {
namespace {

[[noreturn]] void bad_field(const nlohmann::json& object, const char* key, const char* expected) {
  const auto it = object.find(key);
  if (it == object.end()) {
    throw std::runtime_error(std::string("field \"") + key + "\": missing (" + expected + ")");
  }
  throw std::runtime_error(std::string("field \"") + key + "\": " + it->dump() + " is not " +
                           expected);
}

}  // namespace

std::optional<std::vector<std::uint8_t>> hex_decode(std::string_view hex) {
  if (hex.size() % 2 != 0) return std::nullopt;
  auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::vector<std::uint8_t> out(hex.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int hi = digit(hex[2 * i]);
    const int lo = digit(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return out;
}

void read_jsonl(const std::string& path, const char* what,
                const std::function<void(int line, const nlohmann::json& object)>& read,
                JsonlErrors& errors) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open " + what);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const nlohmann::json object = nlohmann::json::parse(line);
      if (!object.is_object()) throw std::runtime_error("not a JSON object");
      read(n, object);
    } catch (const std::exception& e) {
      ++errors.count;
      if (errors.messages.size() < JsonlErrors::kMaxMessages) {
        errors.messages.push_back(path + ":" + std::to_string(n) + ": " + e.what());
      }
    }
  }
}

std::int64_t int_field(const nlohmann::json& object, const char* key, std::int64_t min,
                       std::int64_t max) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) bad_field(object, key, "an integer");
  const bool too_big =
      it->is_number_unsigned() && it->get<std::uint64_t>() > static_cast<std::uint64_t>(max);
  const auto v = it->get<std::int64_t>();
  if (too_big || v < min || v > max) {
    const std::string range = "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    bad_field(object, key, range.c_str());
  }
  return v;
}

double number_field(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number()) bad_field(object, key, "a number");
  return it->get<double>();
}

std::string string_field(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_string()) bad_field(object, key, "a string");
  return it->get<std::string>();
}

std::vector<std::uint8_t> hex_field(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  std::optional<std::vector<std::uint8_t>> bytes;
  if (it != object.end() && it->is_string()) bytes = hex_decode(it->get_ref<const std::string&>());
  if (!bytes) bad_field(object, key, "a string of hex digit pairs");
  return std::move(*bytes);
}

bool has_field(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && !it->is_null();
}

CaptureFile read_capture_file(const std::string& path) {
  CaptureFile f;
  read_jsonl(
      path, "capture file",
      [&f](int line, const nlohmann::json& object) {
        CaptureDatagram d;
        d.line = line;
        d.bytes = hex_field(object, "hex");
        if (has_field(object, "t_recv")) d.t_recv_s = number_field(object, "t_recv");
        if (has_field(object, "src_port")) {
          d.src_port = static_cast<int>(int_field(object, "src_port", 0, 65535));
        }
        f.datagrams.push_back(std::move(d));
      },
      f.errors);
  f.skipped_lines = f.errors.count;
  return f;
}

std::vector<std::vector<std::uint8_t>> read_hex_field_lines(const std::string& path,
                                                            std::string_view key) {
  const std::string k(key);
  std::vector<std::vector<std::uint8_t>> out;
  JsonlErrors errors;
  read_jsonl(
      path, "file",
      [&](int, const nlohmann::json& object) { out.push_back(hex_field(object, k.c_str())); },
      errors);
  if (errors.count > 0) throw std::runtime_error(errors.messages.front());
  return out;
}

}  // namespace twinsight::net
