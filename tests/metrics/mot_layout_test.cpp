#include "twinsight/metrics/mot_layout.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "twinsight/metrics/mot_io.hpp"

namespace twinsight::metrics {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGoodIni =
    "[Sequence]\n"
    "name=MOT17-05-FRCNN\n"
    "imDir=img1\n"
    "frameRate=14\n"
    "seqLength=837\n"
    "imWidth=640\n"
    "imHeight=480\n"
    "imExt=.jpg\n";

/// The MotIoError message of parse_seqinfo(text), or "" when it parses.
std::string seqinfo_error(const std::string& text) {
  try {
    parse_seqinfo(text, "SEQ/seqinfo.ini");
  } catch (const MotIoError& e) {
    return e.what();
  }
  return {};
}

TEST(SeqInfo, ParsesMotChallengeFile) {
  const SeqInfo s = parse_seqinfo(kGoodIni, "seqinfo.ini");
  EXPECT_EQ(s.name, "MOT17-05-FRCNN");
  EXPECT_DOUBLE_EQ(s.frame_rate_hz, 14.0);
  EXPECT_EQ(s.width_px, 640);
  EXPECT_EQ(s.height_px, 480);
  EXPECT_EQ(s.length_frames, 837);
  // CRLF, spaces, comments, other sections, case of keys, a fractional rate.
  const SeqInfo t = parse_seqinfo(
      "; made by hand\r\n[Other]\r\nframeRate = 99\r\n[Sequence]\r\n  FRAMERATE = 29.97 \r\n"
      "imwidth=1920\r\nimHeight=1080\r\n",
      "x");
  EXPECT_DOUBLE_EQ(t.frame_rate_hz, 29.97);
  EXPECT_EQ(t.width_px, 1920);
  EXPECT_EQ(t.length_frames, 0);
}

TEST(SeqInfo, BrokenFileNamesFileAndKey) {
  EXPECT_EQ(seqinfo_error("[Sequence]\nframeRate=25\nimHeight=480\n"),
            "SEQ/seqinfo.ini: missing key 'imWidth' in [Sequence]");
  EXPECT_EQ(seqinfo_error("[Sequence]\nframeRate=fast\nimWidth=640\nimHeight=480\n"),
            "SEQ/seqinfo.ini: key 'frameRate': expected a number > 0, got 'fast'");
  EXPECT_EQ(seqinfo_error("[Sequence]\nframeRate=25\nimWidth=640.5\nimHeight=480\n"),
            "SEQ/seqinfo.ini: key 'imWidth': expected an integer > 0, got '640.5'");
  EXPECT_EQ(seqinfo_error("[Sequence]\nframeRate=0\nimWidth=640\nimHeight=480\n"),
            "SEQ/seqinfo.ini: key 'frameRate': expected a number > 0, got '0'");
  EXPECT_EQ(seqinfo_error("[Sequence]\nframeRate=25\nimWidth=640\nimHeight 480\n"),
            "SEQ/seqinfo.ini:4: expected '[section]' or 'key=value', got 'imHeight 480'");
  EXPECT_EQ(seqinfo_error("[Sequence]\nframeRate=25\nframerate=30\n"),
            "SEQ/seqinfo.ini:3: duplicate key 'framerate'");
  EXPECT_EQ(seqinfo_error("frameRate=25\n"), "SEQ/seqinfo.ini: no [Sequence] section");
  EXPECT_THROW(read_seqinfo("/nonexistent/seqinfo.ini"), MotIoError);
}

TEST(SeqMap, SkipsHeaderAndBlankLines) {
  const auto s = parse_seqmap("name\nMOT17-02-FRCNN\n\nMOT17-04-FRCNN\r\n", "map");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0], "MOT17-02-FRCNN");
  EXPECT_EQ(s[1], "MOT17-04-FRCNN");
  EXPECT_EQ(parse_seqmap("TUD-Campus\n", "map").size(), 1u);
  EXPECT_THROW(parse_seqmap("name\n", "map"), MotIoError);
}

class BenchmarkFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs the tests of this fixture in parallel.
    root_ = fs::path(::testing::TempDir()) /
            (std::string("twinsight_mot_layout_test_") +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    for (const char* s : {"SEQ-B", "SEQ-A"}) {
      fs::create_directories(root_ / "gt" / s / "gt");
      std::ofstream(root_ / "gt" / s / "gt" / "gt.txt") << "1,1,0,0,10,10,1,-1,-1,-1\n";
    }
    fs::create_directories(root_ / "gt" / "not-a-seq");
    fs::create_directories(root_ / "res");
    std::ofstream(root_ / "res" / "SEQ-A.txt") << "1,3,0,0,10,10,1,-1,-1,-1\n";
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string path(const char* p) const { return (root_ / p).string(); }
  fs::path root_;
};

TEST_F(BenchmarkFolder, ListsSequencesAndNamesMissingResult) {
  try {
    list_sequences(path("gt"), path("res"));
    FAIL() << "SEQ-B has no result";
  } catch (const MotIoError& e) {
    EXPECT_NE(std::string(e.what()).find("SEQ-B.txt"), std::string::npos) << e.what();
  }
  std::ofstream(root_ / "res" / "SEQ-B.txt") << "";
  const auto all = list_sequences(path("gt"), path("res"));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "SEQ-A");  // sorted
  EXPECT_EQ(all[0].gt_path, path("gt/SEQ-A/gt/gt.txt"));
  EXPECT_EQ(all[1].result_path, path("res/SEQ-B.txt"));

  std::ofstream(root_ / "map.txt") << "name\nSEQ-B\n";
  const auto mapped = list_sequences(path("gt"), path("res"), path("map.txt"));
  ASSERT_EQ(mapped.size(), 1u);
  EXPECT_EQ(mapped[0].name, "SEQ-B");
  std::ofstream(root_ / "map2.txt") << "name\nSEQ-C\n";
  EXPECT_THROW(list_sequences(path("gt"), path("res"), path("map2.txt")), MotIoError);
}

TEST_F(BenchmarkFolder, ListsTrackingSequencesAndNamesMissingSeqinfo) {
  for (const char* s : {"SEQ-B", "SEQ-A"}) {
    fs::create_directories(root_ / "mot" / s / "det");
    std::ofstream(root_ / "mot" / s / "det" / "det.txt") << "1,-1,0,0,10,10,1,-1,-1,-1\n";
  }
  fs::create_directories(root_ / "mot" / "no-det");
  std::ofstream(root_ / "mot" / "SEQ-A" / "seqinfo.ini") << kGoodIni;
  try {
    list_tracking_sequences(path("mot"), path("out"));
    FAIL() << "SEQ-B has no seqinfo.ini";
  } catch (const MotIoError& e) {
    EXPECT_NE(std::string(e.what()).find("SEQ-B/seqinfo.ini"), std::string::npos) << e.what();
  }
  std::ofstream(root_ / "mot" / "SEQ-B" / "seqinfo.ini") << kGoodIni;
  const auto all = list_tracking_sequences(path("mot"), path("out"));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "SEQ-A");
  EXPECT_EQ(all[0].det_path, path("mot/SEQ-A/det/det.txt"));
  EXPECT_EQ(all[1].seqinfo_path, path("mot/SEQ-B/seqinfo.ini"));
  EXPECT_EQ(all[1].result_path, path("out/SEQ-B.txt"));
  std::ofstream(root_ / "map.txt") << "name\nSEQ-B\n";
  ASSERT_EQ(list_tracking_sequences(path("mot"), path("out"), path("map.txt")).size(), 1u);
  EXPECT_THROW(list_tracking_sequences(path("gt"), path("out")), MotIoError);  // no det/det.txt
}

TEST_F(BenchmarkFolder, SeqinfoBesideOnlyInTheLayout) {
  fs::create_directories(root_ / "S" / "det");
  std::ofstream(root_ / "S" / "det" / "det.txt") << "";
  EXPECT_EQ(seqinfo_beside(path("S/det/det.txt")), "");  // no seqinfo.ini yet
  std::ofstream(root_ / "S" / "seqinfo.ini") << kGoodIni;
  EXPECT_EQ(seqinfo_beside(path("S/det/det.txt")), path("S/seqinfo.ini"));
  std::ofstream(root_ / "S" / "det" / "other.txt") << "";
  EXPECT_EQ(seqinfo_beside(path("S/det/other.txt")), "");
  EXPECT_EQ(seqinfo_beside(path("S/seqinfo.ini")), "");
}

}  // namespace
}  // namespace twinsight::metrics
