#include "twinsight/net/bz2.hpp"

#include <bzlib.h>

#include <algorithm>
#include <climits>

namespace twinsight::net {

const char* to_string(Bz2Result r) {
  switch (r) {
    case Bz2Result::kOk: return "ok";
    case Bz2Result::kCorrupt: return "corrupt";
    case Bz2Result::kTruncated: return "truncated";
    case Bz2Result::kTrailingData: return "trailing_data";
    case Bz2Result::kTooLarge: return "too_large";
    case Bz2Result::kError: return "error";
  }
  return "unknown";
}

Bz2Result bz2_compress(std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out,
                       int block_size_100k, int work_factor) {
  out.clear();
  if (block_size_100k < 1 || block_size_100k > 9 || work_factor < 0 || work_factor > 250 ||
      in.size() > UINT_MAX / 2) {
    return Bz2Result::kError;
  }
  // libbz2's documented worst case: 1% + 600 bytes larger than the input.
  unsigned int len = static_cast<unsigned int>(in.size() + in.size() / 100 + 1200);
  out.resize(len);
  // BZ2_bzBuffToBuffCompress does not modify the source; the API just lacks const.
  // It also rejects a null source, which an empty span may have.
  static char empty_source = 0;
  char* src = in.empty() ? &empty_source
                         : const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  const int ret = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &len, src,
                                           static_cast<unsigned int>(in.size()),
                                           block_size_100k, 0, work_factor);
  if (ret != BZ_OK) {
    out.clear();
    return Bz2Result::kError;
  }
  out.resize(len);
  return Bz2Result::kOk;
}

Bz2Result bz2_decompress(std::span<const std::uint8_t> in, std::size_t max_out_bytes,
                         std::vector<std::uint8_t>& out) {
  out.clear();
  if (in.size() > UINT_MAX) return Bz2Result::kError;
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) return Bz2Result::kError;
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  s.avail_in = static_cast<unsigned int>(in.size());
  constexpr std::size_t kChunk = 64 * 1024;
  Bz2Result result = Bz2Result::kOk;
  std::size_t produced = 0;
  for (;;) {
    // Allow one byte beyond the limit so that "exactly max" and "more than max" differ.
    const std::size_t room = std::min(kChunk, max_out_bytes + 1 - produced);
    out.resize(produced + room);
    s.next_out = reinterpret_cast<char*>(out.data() + produced);
    s.avail_out = static_cast<unsigned int>(room);
    const int ret = BZ2_bzDecompress(&s);
    produced += room - s.avail_out;
    if (produced > max_out_bytes) {
      result = Bz2Result::kTooLarge;
      break;
    }
    if (ret == BZ_STREAM_END) {
      result = s.avail_in == 0 ? Bz2Result::kOk : Bz2Result::kTrailingData;
      break;
    }
    if (ret != BZ_OK) {
      result = (ret == BZ_MEM_ERROR || ret == BZ_PARAM_ERROR) ? Bz2Result::kError
                                                               : Bz2Result::kCorrupt;
      break;
    }
    if (s.avail_in == 0 && s.avail_out != 0) {
      // All input consumed, output room left, and still no end of stream.
      result = Bz2Result::kTruncated;
      break;
    }
  }
  BZ2_bzDecompressEnd(&s);
  if (result != Bz2Result::kOk) {
    out.clear();
  } else {
    out.resize(produced);
  }
  return result;
}

}  // namespace twinsight::net
