#include "twinsight/net/capture.hpp"

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace twinsight::net {

std::optional<std::string_view> json_field(std::string_view line, std::string_view key) {
  std::string quoted;
  quoted.reserve(key.size() + 2);
  quoted.push_back('"');
  quoted.append(key);
  quoted.push_back('"');
  std::size_t pos = 0;
  while ((pos = line.find(quoted, pos)) != std::string_view::npos) {
    std::size_t i = pos + quoted.size();
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size() || line[i] != ':') {
      pos += quoted.size();  // it was a value, not a key
      continue;
    }
    ++i;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) return std::nullopt;
    if (line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      if (end == std::string_view::npos) return std::nullopt;
      return line.substr(i + 1, end - i - 1);
    }
    std::size_t end = i;
    while (end < line.size() && line[end] != ',' && line[end] != '}' && line[end] != ' ') ++end;
    if (end == i) return std::nullopt;
    return line.substr(i, end - i);
  }
  return std::nullopt;
}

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

CaptureFile read_capture_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open capture file");
  CaptureFile f;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto hex = json_field(line, "hex");
    std::optional<std::vector<std::uint8_t>> bytes;
    if (hex) bytes = hex_decode(*hex);
    if (!bytes) {
      ++f.skipped_lines;
      continue;
    }
    CaptureDatagram d;
    d.line = n;
    d.bytes = std::move(*bytes);
    if (const auto t = json_field(line, "t_recv")) d.t_recv_s = std::atof(std::string(*t).c_str());
    if (const auto p = json_field(line, "src_port")) d.src_port = std::atoi(std::string(*p).c_str());
    f.datagrams.push_back(std::move(d));
  }
  return f;
}

std::vector<std::vector<std::uint8_t>> read_hex_field_lines(const std::string& path,
                                                            std::string_view key) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::vector<std::uint8_t>> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto hex = json_field(line, key);
    auto bytes = hex ? hex_decode(*hex) : std::nullopt;
    if (!bytes) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": no valid hex field '" +
                               std::string(key) + "'");
    }
    out.push_back(std::move(*bytes));
  }
  return out;
}

}  // namespace twinsight::net
