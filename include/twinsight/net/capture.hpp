// Reading capture files (tests/data/nimbro/*.jsonl): one JSON object per line. A tiny
// tolerant field extractor, no JSON library: it finds `"key": value` on a line and returns a
// string's contents (no escape processing; hex and names need none) or a number's text.
// Thread-compatible.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace twinsight::net {

/// The raw value text of `key` on one JSON line: a string's contents without quotes, or the
/// characters of a number/literal. nullopt when the key is absent or the line is malformed.
std::optional<std::string_view> json_field(std::string_view line, std::string_view key);

/// Hex text -> bytes; nullopt on an odd length or a non-hex character.
std::optional<std::vector<std::uint8_t>> hex_decode(std::string_view hex);

struct CaptureDatagram {
  int line = 0;                    ///< 1-based line number in the file.
  double t_recv_s = 0.0;           ///< 0 when absent.
  int src_port = 0;                ///< 0 when absent.
  std::vector<std::uint8_t> bytes; ///< The "hex" field.
};

struct CaptureFile {
  std::vector<CaptureDatagram> datagrams;
  int skipped_lines = 0;  ///< Non-empty lines without a valid "hex" field.
};

/// Reads every line's "hex" (and t_recv, src_port when present). Throws std::runtime_error
/// naming the file when it cannot be opened (tools and tests only, not the hot path).
CaptureFile read_capture_file(const std::string& path);

/// Every line's string field `key` decoded from hex (e.g. "serialized_hex" of a
/// .published.jsonl). Throws std::runtime_error naming file and line on a bad line.
std::vector<std::vector<std::uint8_t>> read_hex_field_lines(const std::string& path,
                                                            std::string_view key);

}  // namespace twinsight::net
