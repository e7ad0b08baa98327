// `twinsight eval-mot`, `eval --mot` and `track --seq` through tools_main().
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "twinsight/tools/main.hpp"

namespace twinsight::tools {
namespace {

namespace fs = std::filesystem;

std::string tud(const std::string& seq, const std::string& file) {
  return std::string(TWINSIGHT_TEST_DATA_DIR) + "/motchallenge/" + seq + "/" + file;
}

/// Runs `twinsight args...`; returns the exit code, stdout in `out`.
int run(std::vector<std::string> args, std::string& out) {
  args.insert(args.begin(), "twinsight");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  const int rc = tools_main(static_cast<int>(argv.size()), argv.data());
  std::fflush(stdout);
  out = ::testing::internal::GetCapturedStdout();
  return rc;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(EvalMotCommand, JsonParsesBack) {
  std::string out;
  ASSERT_EQ(
      run({"eval-mot", tud("TUD-Campus", "gt.txt"), tud("TUD-Campus", "tracker_result.txt"),
           tud("TUD-Stadtmitte", "gt.txt"), tud("TUD-Stadtmitte", "tracker_result.txt"), "--json"},
          out),
      0);
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_EQ(j.at("sequences").size(), 2u);
  EXPECT_EQ(j.at("sequences").at(1).at("name"), "TUD-Stadtmitte");
  EXPECT_NEAR(j.at("sequences").at(1).at("mota").get<double>(), .564014, 1e-3);
  EXPECT_EQ(j.at("combined").at("counts").at("fp"), 58);
  EXPECT_NEAR(j.at("combined").at("idf1").get<double>(), .624296, 1e-3);
}

TEST(EvalMotCommand, EvalMotJsonParsesBack) {
  std::string out;
  ASSERT_EQ(run({"eval", "--mot", tud("TUD-Campus", "gt.txt"),
                 tud("TUD-Campus", "tracker_result.txt"), "--json"},
                out),
            0);
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_EQ(j.at("sequences").size(), 1u);
  EXPECT_EQ(j.at("sequences").at(0).at("name"), "TUD-Campus");
  EXPECT_NEAR(j.at("combined").at("hota").get<double>(), 0.391397, 1e-3);
}

TEST(TrackCommand, SeqFolderReadsSeqinfo) {
  const fs::path root = fs::path(::testing::TempDir()) / "twinsight_track_seq_test";
  fs::remove_all(root);
  fs::create_directories(root / "TUD-Campus" / "det");
  fs::copy_file(tud("TUD-Campus", "det.txt"), root / "TUD-Campus" / "det" / "det.txt");
  std::ofstream(root / "TUD-Campus" / "seqinfo.ini")
      << "[Sequence]\nname=TUD-Campus\nframeRate=25\nseqLength=71\nimWidth=640\nimHeight=480\n";
  std::string out;
  ASSERT_EQ(
      run({"track", "--seq", (root / "TUD-Campus").string(), "--out", (root / "seq.txt").string()},
          out),
      0);
  ASSERT_EQ(run({"track", "--det", tud("TUD-Campus", "det.txt"), "--out",
                 (root / "det.txt").string(), "--fps", "25", "--size", "640x480"},
                out),
            0);
  const std::string seq = read_file(root / "seq.txt");
  EXPECT_FALSE(seq.empty());
  EXPECT_EQ(seq, read_file(root / "det.txt"));

  std::ofstream(root / "TUD-Campus" / "seqinfo.ini") << "[Sequence]\nframeRate=25\nimWidth=640\n";
  EXPECT_EQ(
      run({"track", "--seq", (root / "TUD-Campus").string(), "--out", (root / "bad.txt").string()},
          out),
      1);
  fs::remove_all(root);
}

}  // namespace
}  // namespace twinsight::tools
