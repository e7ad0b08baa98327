#include "twinsight/core/histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace twinsight {
namespace {

TEST(Histogram, EmptyReadsZero) {
  const Histogram h(0.5, 10);
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.percentile(0.5), 0.0);
  EXPECT_EQ(h.max(), 0.0);
  EXPECT_EQ(h.mean(), 0.0);
  EXPECT_EQ(h.bin_count(), 11U);
}

TEST(Histogram, RejectsBadLayouts) {
  EXPECT_THROW(Histogram(0.0, 10), std::invalid_argument);
  EXPECT_THROW(Histogram(-1.0, 10), std::invalid_argument);
  EXPECT_THROW(Histogram(NAN, 10), std::invalid_argument);
  EXPECT_THROW(Histogram(1.0, 0), std::invalid_argument);
}

TEST(Histogram, BinsEdgesAndOverflow) {
  Histogram h(1.0, 4);  // [0,1) [1,2) [2,3) [3,4) [4,inf)
  h.add(0.0);
  h.add(0.99);
  h.add(1.0);
  h.add(3.5);
  h.add(4.0);
  h.add(1e9);
  h.add(-2.0);  // counted as 0
  h.add(NAN);   // not counted
  EXPECT_EQ(h.count(), 7U);
  EXPECT_EQ(h.rejected(), 1U);
  EXPECT_EQ(h.bin(0), 3U);
  EXPECT_EQ(h.bin(1), 1U);
  EXPECT_EQ(h.bin(2), 0U);
  EXPECT_EQ(h.bin(3), 1U);
  EXPECT_EQ(h.bin(4), 2U);
  EXPECT_EQ(h.bin_lo(4), 4.0);
  EXPECT_TRUE(std::isinf(h.bin_hi(4)));
  EXPECT_EQ(h.max(), 1e9);
}

TEST(Histogram, PercentilesAreUpperBinEdgesCappedAtMax) {
  Histogram h(0.1, 1000);
  for (int i = 1; i <= 100; ++i) h.add(i * 0.1 - 0.05);  // 0.05 .. 9.95, one per bin
  EXPECT_NEAR(h.percentile(0.5), 5.0, 1e-9);   // 50th value 4.95 -> bin [4.9, 5.0)
  EXPECT_NEAR(h.percentile(0.99), 9.9, 1e-9);  // 99th value 9.85
  EXPECT_NEAR(h.percentile(1.0), 9.95, 1e-9);  // capped at the max, not the edge 10.0
  EXPECT_NEAR(h.percentile(0.0), 0.1, 1e-9);  // rank 1: the first bin [0, 0.1)
  EXPECT_NEAR(h.mean(), 5.0, 1e-9);
}

TEST(Histogram, PercentileNeverBelowTheTrueValueAndWithinOneBin) {
  std::mt19937 rng(7);
  std::exponential_distribution<double> lat(0.2);
  Histogram h(0.25, 400);
  std::vector<double> v;
  for (int i = 0; i < 5000; ++i) {
    const double x = lat(rng);
    v.push_back(x);
    h.add(x);
  }
  std::sort(v.begin(), v.end());
  for (const double q : {0.5, 0.9, 0.99}) {
    const double exact = v[static_cast<std::size_t>(std::ceil(q * 5000.0)) - 1];
    EXPECT_GE(h.percentile(q), exact) << q;
    EXPECT_LE(h.percentile(q), exact + 0.25) << q;
  }
}

TEST(Histogram, OverflowPercentileIsTheMax) {
  Histogram h(1.0, 2);
  h.add(0.5);
  h.add(50.0);
  h.add(70.0);
  EXPECT_EQ(h.percentile(0.99), 70.0);
  EXPECT_EQ(h.percentile(0.3), 1.0);
}

TEST(Histogram, MergeAndReset) {
  Histogram a(1.0, 4), b(1.0, 4), c(2.0, 4);
  a.add(0.5);
  b.add(2.5);
  b.add(9.0);
  a.merge(b);
  EXPECT_EQ(a.count(), 3U);
  EXPECT_EQ(a.bin(2), 1U);
  EXPECT_EQ(a.bin(4), 1U);
  EXPECT_EQ(a.max(), 9.0);
  EXPECT_THROW(a.merge(c), std::invalid_argument);
  a.reset();
  EXPECT_EQ(a.count(), 0U);
  EXPECT_EQ(a.bin(4), 0U);
  EXPECT_EQ(a.max(), 0.0);
}

TEST(Histogram, CsvHasHeaderEveryBinAndInfOverflow) {
  Histogram h(0.5, 3);
  h.add(0.2);
  h.add(0.7);
  h.add(0.8);
  h.add(100.0);
  std::ostringstream out;
  ASSERT_TRUE(write_histogram_csv(h, "ms", out));
  EXPECT_EQ(out.str(),
            "bin_lo_ms,bin_hi_ms,count\n0,0.5,1\n0.5,1,2\n1,1.5,0\n1.5,inf,1\n");
  std::ostringstream sparse;
  ASSERT_TRUE(write_histogram_csv(h, "ms", sparse, /*skip_empty=*/true));
  EXPECT_EQ(sparse.str(), "bin_lo_ms,bin_hi_ms,count\n0,0.5,1\n0.5,1,2\n1.5,inf,1\n");
}

TEST(Histogram, CsvFileIsWrittenAndErrorsNameThePath) {
  const auto dir = std::filesystem::temp_directory_path() / "twinsight_hist_test";
  std::filesystem::create_directories(dir);
  Histogram h(1.0, 2);
  h.add(1.5);
  const std::string path = (dir / "h.csv").string();
  EXPECT_EQ(write_histogram_csv_file(h, "ms", path), "");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "bin_lo_ms,bin_hi_ms,count\n0,1,0\n1,2,1\n2,inf,0\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::string bad = (dir / "no_such_dir" / "h.csv").string();
  const std::string err = write_histogram_csv_file(h, "ms", bad);
  EXPECT_NE(err.find(bad), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace twinsight
