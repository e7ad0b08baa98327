#include "twinsight/net/bz2.hpp"

#include <bzlib.h>
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include <random>

namespace twinsight::net {
namespace {

std::vector<std::uint8_t> random_bytes(std::size_t n, unsigned seed, int alphabet = 256) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, alphabet - 1);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(d(rng));
  return v;
}

TEST(Bz2, RoundTrip) {
  for (std::size_t n : {0U, 1U, 48U, 5000U, 300000U}) {
    SCOPED_TRACE(n);
    const auto in = random_bytes(n, 42, 20);
    std::vector<std::uint8_t> c, out;
    ASSERT_EQ(bz2_compress(in, c), Bz2Result::kOk);
    EXPECT_EQ(c[3], '3');  // "BZh3": the reference's block size
    ASSERT_EQ(bz2_decompress(c, n, out), Bz2Result::kOk);
    EXPECT_EQ(out, in);
  }
}

TEST(Bz2, RejectsBombs) {
  const std::vector<std::uint8_t> zeros(10'000'000, 0);
  std::vector<std::uint8_t> c, out;
  ASSERT_EQ(bz2_compress(zeros, c, 9), Bz2Result::kOk);
  EXPECT_LT(c.size(), 1000U);
  EXPECT_EQ(bz2_decompress(c, 1 << 20, out), Bz2Result::kTooLarge);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(bz2_decompress(c, zeros.size() - 1, out), Bz2Result::kTooLarge);
  EXPECT_EQ(bz2_decompress(c, zeros.size(), out), Bz2Result::kOk);
  EXPECT_EQ(out.size(), zeros.size());
}

TEST(Bz2, RejectsDamagedStreams) {
  const auto in = random_bytes(4000, 7, 16);
  std::vector<std::uint8_t> c, out;
  ASSERT_EQ(bz2_compress(in, c), Bz2Result::kOk);
  auto truncated = c;
  truncated.resize(c.size() / 2);
  EXPECT_EQ(bz2_decompress(truncated, 1 << 20, out), Bz2Result::kTruncated);
  auto trailing = c;
  trailing.push_back(0);
  EXPECT_EQ(bz2_decompress(trailing, 1 << 20, out), Bz2Result::kTrailingData);
  auto flipped = c;
  flipped[c.size() / 2] ^= 0x10;
  EXPECT_NE(bz2_decompress(flipped, 1 << 20, out), Bz2Result::kOk);
  const std::vector<std::uint8_t> junk = {'n', 'o', 't', 'b', 'z', '2'};
  EXPECT_EQ(bz2_decompress(junk, 1 << 20, out), Bz2Result::kCorrupt);
  EXPECT_EQ(bz2_decompress({}, 1 << 20, out), Bz2Result::kTruncated);
}

TEST(Bz2, SameStreamsAsLibbz2sBuffToBuffCompressForEveryBlockSize) {
  // compress() drives the stream itself (for its buffer cache): its output must stay
  // libbz2's own, interleaving block sizes so that cached buffers of other sizes are around.
  std::vector<std::uint8_t> text;
  for (int i = 0; i < 5000; ++i) text.push_back(static_cast<std::uint8_t>((i * 7919) % 251));
  for (int round = 0; round < 3; ++round) {
    for (int block = 1; block <= 9; block += 4) {
      std::vector<std::uint8_t> ours;
      ASSERT_EQ(bz2_compress(text, ours, block, 30), Bz2Result::kOk);
      std::vector<char> ref(text.size() * 2 + 1200);
      auto len = static_cast<unsigned int>(ref.size());
      ASSERT_EQ(BZ2_bzBuffToBuffCompress(ref.data(), &len,
                                         reinterpret_cast<char*>(text.data()),
                                         static_cast<unsigned int>(text.size()), block, 0, 30),
                BZ_OK);
      ASSERT_EQ(ours.size(), len) << "block " << block;
      EXPECT_EQ(0, std::memcmp(ours.data(), ref.data(), len)) << "block " << block;
      std::vector<std::uint8_t> back;
      ASSERT_EQ(bz2_decompress(ours, text.size(), back), Bz2Result::kOk);
      EXPECT_EQ(back, text);
    }
  }
}

TEST(Bz2, ThreadsRoundTripAtTheSameTime) {
  // Each thread has its own buffer cache; none sees another's streams.
  std::vector<std::thread> threads;
  std::vector<int> failures(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([t, &failures] {
      std::vector<std::uint8_t> in(300 + 100 * t, static_cast<std::uint8_t>('a' + t));
      for (int i = 0; i < 50; ++i) {
        in[static_cast<std::size_t>(i) % in.size()] = static_cast<std::uint8_t>(i);
        std::vector<std::uint8_t> z, back;
        if (bz2_compress(in, z) != Bz2Result::kOk ||
            bz2_decompress(z, in.size(), back) != Bz2Result::kOk || back != in) {
          ++failures[static_cast<std::size_t>(t)];
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures, std::vector<int>(4, 0));
}

}  // namespace
}  // namespace twinsight::net
