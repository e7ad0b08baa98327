// Result codes for the hot path: stages return a status instead of throwing.
#pragma once
#include <cstdint>
#include <string>

namespace twinsight {

enum class StatusCode : std::uint8_t { kOk, kInvalidInput, kIoError, kNotFound, kUnavailable, kEndOfStream, kInternal };

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;
  static Status ok() { return {}; }
  static Status error(StatusCode c, std::string m) { return {c, std::move(m)}; }
  [[nodiscard]] bool is_ok() const { return code == StatusCode::kOk; }
};

}  // namespace twinsight
