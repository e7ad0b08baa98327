#include "twinsight/net/bz2.hpp"

#include <bzlib.h>

#include <algorithm>
#include <climits>
#include <cstddef>
#include <new>

namespace twinsight::net {
namespace {

// libbz2 allocates the same work buffers for every stream: about 1.2 MB to decompress and
// 2.7 MB to compress a block-size-3 stream, i.e. per heading datagram. This per-thread
// cache hands them back instead of a malloc/free of megabytes each time (page faults; and
// under TSan each free of a big block resets its shadow memory: 15 ms a datagram).
// Thread-local: the functions stay free of shared state.
class BufferCache {
 public:
  ~BufferCache() {
    for (const Block& b : free_) ::operator delete(b.base);
  }
  void* take(std::size_t bytes) {
    for (std::size_t i = 0; i < free_.size(); ++i) {
      if (free_[i].bytes == bytes) {
        void* p = free_[i].base;
        cached_bytes_ -= bytes;
        free_[i] = free_.back();
        free_.pop_back();
        return user(p);
      }
    }
    void* p = ::operator new(bytes + kHeader, std::nothrow);
    if (p == nullptr) return nullptr;
    *static_cast<std::size_t*>(p) = bytes;
    return user(p);
  }
  void give(void* user_ptr) {
    if (user_ptr == nullptr) return;
    void* p = static_cast<char*>(user_ptr) - kHeader;
    const std::size_t bytes = *static_cast<std::size_t*>(p);
    if (cached_bytes_ + bytes > kMaxCachedBytes || free_.size() >= kMaxBlocks) {
      ::operator delete(p);
      return;
    }
    cached_bytes_ += bytes;
    free_.push_back(Block{p, bytes});
  }

 private:
  static constexpr std::size_t kHeader = alignof(std::max_align_t);  // keeps the user's alignment
  static constexpr std::size_t kMaxCachedBytes = 8U << 20;
  static constexpr std::size_t kMaxBlocks = 8;
  struct Block {
    void* base;
    std::size_t bytes;
  };
  static void* user(void* base) { return static_cast<char*>(base) + kHeader; }
  std::vector<Block> free_;
  std::size_t cached_bytes_ = 0;
};

BufferCache& cache() {
  thread_local BufferCache c;
  return c;
}
void* cached_alloc(void* /*opaque*/, int n, int m) {
  if (n < 0 || m < 0) return nullptr;
  return cache().take(static_cast<std::size_t>(n) * static_cast<std::size_t>(m));
}
void cached_free(void* /*opaque*/, void* p) { cache().give(p); }

}  // namespace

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
  // What BZ2_bzBuffToBuffCompress does (same stream, byte for byte), with cached buffers.
  bz_stream s{};
  s.bzalloc = cached_alloc;
  s.bzfree = cached_free;
  if (BZ2_bzCompressInit(&s, block_size_100k, 0, work_factor) != BZ_OK) {
    out.clear();
    return Bz2Result::kError;
  }
  s.next_in = src;
  s.avail_in = static_cast<unsigned int>(in.size());
  s.next_out = reinterpret_cast<char*>(out.data());
  s.avail_out = len;
  const int ret = BZ2_bzCompress(&s, BZ_FINISH);
  const unsigned int written = len - s.avail_out;
  BZ2_bzCompressEnd(&s);
  if (ret != BZ_STREAM_END) {
    out.clear();
    return Bz2Result::kError;
  }
  out.resize(written);
  return Bz2Result::kOk;
}

Bz2Result bz2_decompress(std::span<const std::uint8_t> in, std::size_t max_out_bytes,
                         std::vector<std::uint8_t>& out) {
  out.clear();
  if (in.size() > UINT_MAX) return Bz2Result::kError;
  bz_stream s{};
  s.bzalloc = cached_alloc;
  s.bzfree = cached_free;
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
