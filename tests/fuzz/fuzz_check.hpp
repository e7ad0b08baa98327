// Helpers shared by the libFuzzer targets (tests/fuzz/*_fuzz.cpp): an always-on check that
// aborts with a message (libFuzzer then saves the input as a crash artifact) and a cursor
// that splits the fuzzer's bytes into fields. Single-threaded, like the targets.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

/// Aborts (a libFuzzer crash) when `cond` is false, naming the file, line and condition.
#define FUZZ_CHECK(cond)                                                                  \
  do {                                                                                    \
    if (!(cond)) {                                                                        \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                       \
    }                                                                                     \
  } while (false)

namespace twinsight::fuzz {

/// Reads fields off the front of the input; past the end it yields zeros / empty spans.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const { return pos_ >= size_; }
  [[nodiscard]] std::size_t left() const { return size_ - pos_; }

  std::uint8_t u8() { return empty() ? 0 : data_[pos_++]; }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (u8() << 8));
  }
  /// The next min(n, left()) bytes.
  std::span<const std::uint8_t> bytes(std::size_t n) {
    n = std::min(n, left());
    std::span<const std::uint8_t> s(data_ + pos_, n);
    pos_ += n;
    return s;
  }
  std::span<const std::uint8_t> rest() { return bytes(left()); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace twinsight::fuzz
