#include "twinsight/net/bz2.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace twinsight::net
