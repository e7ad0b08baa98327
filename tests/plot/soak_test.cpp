#include "twinsight/plot/soak.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "plot/test_util.hpp"

namespace twinsight::plot {
namespace {

const std::string kSoak =
    "t_s,rss_kib,fps_in,fps_out,drops_total,latency_p50_ms,latency_p99_ms,latency_max_ms\n"
    "0,51200,30.0,29.9,0,9.1,20.5,31.0\n"
    "10,51264,30.0,30.0,1,9.0,21.0,40.2\n"
    "\n"
    "20,51300,29.8,29.5,3,9.4,22.3,35.5\n";
const std::string kHist =
    "bin_lo_ms,bin_hi_ms,count\n"
    "0,5,10\n5,10,600\n10,15,300\n15,20,80\n20,25,10\n";

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string error_of(const std::string& text, bool soak) {
  try {
    if (soak) {
      parse_soak_csv(text, "dir/soak.csv");
    } else {
      parse_latency_hist_csv(text, "dir/latency_hist.csv");
    }
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Soak, ParsesSamplesAndBins) {
  const std::vector<SoakSample> s = parse_soak_csv(kSoak, "soak.csv");
  ASSERT_EQ(s.size(), 3U);
  EXPECT_DOUBLE_EQ(s[2].t_s, 20.0);
  EXPECT_DOUBLE_EQ(s[1].rss_kib, 51264.0);
  EXPECT_DOUBLE_EQ(s[2].fps_out, 29.5);
  EXPECT_DOUBLE_EQ(s[2].drops_total, 3.0);
  EXPECT_DOUBLE_EQ(s[1].latency_max_ms, 40.2);
  const std::vector<Bin> b = parse_latency_hist_csv(kHist, "h.csv");
  ASSERT_EQ(b.size(), 5U);
  EXPECT_DOUBLE_EQ(b[1].count, 600.0);
  EXPECT_DOUBLE_EQ(b[4].hi, 25.0);
}

TEST(Soak, WrongHeaderNamesFileAndLine) {
  const std::string e = error_of("t_s,rss_kib\n1,2\n", true);
  EXPECT_NE(e.find("dir/soak.csv:1: header is 't_s,rss_kib'"), std::string::npos) << e;
  const std::string e2 = error_of("\n\nbin_lo_ms,bin_hi_ms,count,extra\n", false);
  EXPECT_NE(e2.find("dir/latency_hist.csv:3: header"), std::string::npos) << e2;
}

TEST(Soak, BadNumberNamesFileLineAndColumn) {
  std::string text = kSoak;
  text.replace(text.find("29.8"), 4, "abc");  // line 5 (after a blank line), column 3
  const std::string e = error_of(text, true);
  EXPECT_NE(e.find("dir/soak.csv:5:3: column 'fps_in': not a finite number: 'abc'"),
            std::string::npos)
      << e;
  const std::string nan = error_of("bin_lo_ms,bin_hi_ms,count\n0,5,nan\n", false);
  EXPECT_NE(nan.find("dir/latency_hist.csv:2:3: column 'count'"), std::string::npos) << nan;
}

TEST(Soak, WrongFieldCountAndBadValuesAreErrors) {
  EXPECT_NE(error_of("bin_lo_ms,bin_hi_ms,count\n0,5\n", false).find("line 2"), std::string::npos);
  EXPECT_NE(error_of("bin_lo_ms,bin_hi_ms,count\n5,5,1\n", false)
                .find("dir/latency_hist.csv:2:2: column 'bin_hi_ms': not above bin_lo_ms"),
            std::string::npos);
  EXPECT_NE(error_of("bin_lo_ms,bin_hi_ms,count\n0,5,-1\n", false).find(":2:3: column 'count'"),
            std::string::npos);
  std::string neg = kSoak;
  neg.replace(neg.find("51264"), 5, "-5");
  EXPECT_NE(error_of(neg, true).find("dir/soak.csv:3:2: column 'rss_kib': negative"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kSoakHeader) + "\n", true).find("no data rows"),
            std::string::npos);
  EXPECT_NE(error_of("", true).find("empty file"), std::string::npos);
}

TEST(Soak, WritesFourPngsIntoTheFolder) {
  testing::TempDir dir;
  write(dir.str() + "/soak.csv", kSoak);
  write(dir.str() + "/latency_hist.csv", kHist);
  SoakPlots plots;
  ASSERT_TRUE(write_soak_plots(dir.str(), plots).is_ok());
  ASSERT_EQ(plots.written.size(), 4U);
  for (const char* f : {"fps.png", "rss.png", "latency_hist.png", "latency_over_time.png"}) {
    const cv::Mat img = cv::imread(dir.str() + "/" + f);
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_EQ(img.size(), cv::Size(900, 500)) << f;
    // The series / bars are drawn in the palette's first colour.
    EXPECT_GT(testing::count_color(img, palette(0), 30), 200) << f;
  }
}

TEST(Soak, MissingFileIsNamed) {
  testing::TempDir dir;
  write(dir.str() + "/soak.csv", kSoak);
  SoakPlots plots;
  try {
    (void)write_soak_plots(dir.str(), plots);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.str() + "/latency_hist.csv: cannot open file"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(plots.written.empty());
}

// The daemon's histogram ends with its overflow bin [lo, inf) (core/histogram.hpp).
TEST(Soak, OverflowBinOnlyLastAndDrawnOneBinWide) {
  const std::vector<Bin> b =
      parse_latency_hist_csv("bin_lo_ms,bin_hi_ms,count\n0,5,1\n5,10,2\n10,inf,3\n", "h.csv");
  ASSERT_EQ(b.size(), 3U);
  EXPECT_DOUBLE_EQ(b[2].lo, 10.0);
  EXPECT_DOUBLE_EQ(b[2].hi, 15.0);
  EXPECT_DOUBLE_EQ(b[2].count, 3.0);
  EXPECT_NE(error_of("bin_lo_ms,bin_hi_ms,count\n0,inf,1\n5,10,2\n", false).find("last row"),
            std::string::npos);
  EXPECT_NE(error_of("bin_lo_ms,bin_hi_ms,count\n0,5,1\n5,-inf,2\n", false), "");
}

}  // namespace
}  // namespace twinsight::plot
