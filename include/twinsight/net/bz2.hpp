// bz2 (libbz2) compression for NimbRo payloads. Pure functions; thread-safe (no shared
// state: libbz2's work buffers are cached per thread). Hot path: results are enums,
// nothing throws.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace twinsight::net {

enum class Bz2Result : std::uint8_t {
  kOk,
  kCorrupt,       ///< Not a bz2 stream, or its data/CRC is damaged.
  kTruncated,     ///< The input ends before the end-of-stream marker.
  kTrailingData,  ///< Bytes follow the end of the (first) stream.
  kTooLarge,      ///< Output would exceed max_out_bytes (decompression bomb guard).
  kError,         ///< libbz2 failed otherwise (memory, bad parameters).
};

const char* to_string(Bz2Result r);

/// The reference NimbRo sender's settings: BZ2_bzBuffToBuffCompress(..., blockSize100k = 3,
/// verbosity = 0, workFactor = 30). With these, compress() reproduces its streams byte for byte.
constexpr int kNimbroBz2BlockSize100k = 3;
constexpr int kNimbroBz2WorkFactor = 30;

/// Compresses `in` into `out` (replaced). block_size_100k in [1, 9], work_factor in [0, 250].
Bz2Result bz2_compress(std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out,
                       int block_size_100k = kNimbroBz2BlockSize100k,
                       int work_factor = kNimbroBz2WorkFactor);

/// Decompresses exactly one bz2 stream `in` into `out` (replaced). Stops and returns kTooLarge
/// as soon as more than `max_out_bytes` would be produced; never allocates more than
/// max_out_bytes (+ one 64 KiB chunk) for the output.
Bz2Result bz2_decompress(std::span<const std::uint8_t> in, std::size_t max_out_bytes,
                         std::vector<std::uint8_t>& out);

}  // namespace twinsight::net
