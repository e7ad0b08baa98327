// Reading JSON-lines files: the NimbRo captures (tests/data/nimbro/*.jsonl) and, through
// read_jsonl() and the field readers, a recording's datagrams.jsonl. Each line is parsed with
// nlohmann::json; a line that is not a JSON object, or lacks a field its reader needs, is
// counted and described ("FILE:LINE: what"), never thrown. Thread-compatible.
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace twinsight::net {

/// Hex text -> bytes; nullopt on an odd length or a non-hex character.
std::optional<std::vector<std::uint8_t>> hex_decode(std::string_view hex);

/// The lines of a JSON-lines file that gave no record.
struct JsonlErrors {
  static constexpr std::size_t kMaxMessages = 10;
  int count = 0;                      ///< Non-empty lines skipped.
  std::vector<std::string> messages;  ///< "FILE:LINE: what" of the first kMaxMessages.
};

/// Reads `path` line by line; each non-empty line must be a JSON object, handed to
/// `read(line, object)` (line 1-based). A line that does not parse, or whose `read` throws
/// (std::exception: its what() names the field), is counted in `errors` and skipped. Throws
/// std::runtime_error "PATH: cannot open <what>" when the file cannot be opened.
void read_jsonl(const std::string& path, const char* what,
                const std::function<void(int line, const nlohmann::json& object)>& read,
                JsonlErrors& errors);

// Field readers for read_jsonl(): std::runtime_error naming the field and its value when the
// field is absent or of the wrong kind.
/// An integer field in [min, max].
std::int64_t int_field(const nlohmann::json& object, const char* key, std::int64_t min,
                       std::int64_t max);
/// A number field (integer or not).
double number_field(const nlohmann::json& object, const char* key);
/// A string field.
std::string string_field(const nlohmann::json& object, const char* key);
/// A string field of hex digits, decoded.
std::vector<std::uint8_t> hex_field(const nlohmann::json& object, const char* key);
/// Whether `object` has `key` (not null).
bool has_field(const nlohmann::json& object, const char* key);

struct CaptureDatagram {
  int line = 0;                    ///< 1-based line number in the file.
  double t_recv_s = 0.0;           ///< 0 when absent.
  int src_port = 0;                ///< 0 when absent.
  std::vector<std::uint8_t> bytes; ///< The "hex" field.
};

struct CaptureFile {
  std::vector<CaptureDatagram> datagrams;
  int skipped_lines = 0;  ///< Non-empty lines that are no JSON object or lack a valid "hex".
  JsonlErrors errors;     ///< What was wrong with them.
};

/// Reads every line's "hex" (and "t_recv" seconds, "src_port" when present). Throws
/// std::runtime_error naming the file when it cannot be opened (tools and tests only, not the
/// hot path).
CaptureFile read_capture_file(const std::string& path);

/// Every line's string field `key` decoded from hex (e.g. "serialized_hex" of a
/// .published.jsonl). Throws std::runtime_error naming file and line on a bad line.
std::vector<std::vector<std::uint8_t>> read_hex_field_lines(const std::string& path,
                                                            std::string_view key);

}  // namespace twinsight::net
