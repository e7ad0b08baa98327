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

/// Runs `twinsight args...`; returns the exit code, stderr in `err`.
int run_err(std::vector<std::string> args, std::string& err) {
  ::testing::internal::CaptureStderr();
  std::string out;
  const int rc = run(std::move(args), out);
  err = ::testing::internal::GetCapturedStderr();
  return rc;
}

/// ROOT/NAME/det/det.txt (TUD-Campus's detections) and ROOT/NAME/seqinfo.ini.
void write_sequence(const fs::path& root, const std::string& name, const std::string& ini) {
  fs::create_directories(root / name / "det");
  fs::copy_file(tud("TUD-Campus", "det.txt"), root / name / "det" / "det.txt",
                fs::copy_options::overwrite_existing);
  std::ofstream(root / name / "seqinfo.ini") << ini;
}

TEST(TrackCommand, DetInTheLayoutReadsSeqinfo) {
  const fs::path root = fs::path(::testing::TempDir()) / "twinsight_track_det_layout_test";
  fs::remove_all(root);
  write_sequence(root, "S", "[Sequence]\nframeRate=10\nimWidth=640\nimHeight=480\n");
  const std::string det = (root / "S" / "det" / "det.txt").string();
  std::string err;
  ASSERT_EQ(run_err({"track", "--det", det, "--out", (root / "ini.txt").string()}, err), 0);
  EXPECT_NE(err.find("10 fps, 640x480, seqinfo.ini"), std::string::npos) << err;
  ASSERT_EQ(run_err({"track", "--det", det, "--out", (root / "flag10.txt").string(), "--fps", "10",
                     "--size", "640x480"},
                    err),
            0);
  ASSERT_EQ(
      run_err({"track", "--det", det, "--out", (root / "flag25.txt").string(), "--fps", "25"}, err),
      0);
  EXPECT_NE(err.find("25 fps"), std::string::npos) << err;  // --fps overrides seqinfo.ini
  EXPECT_EQ(read_file(root / "ini.txt"), read_file(root / "flag10.txt"));
  EXPECT_NE(read_file(root / "ini.txt"), read_file(root / "flag25.txt"));

  std::ofstream(root / "S" / "seqinfo.ini")
      << "[Sequence]\nframeRate=10\nimWidth=640\nimHeight=tall\n";
  EXPECT_EQ(run_err({"track", "--det", det, "--out", (root / "bad.txt").string()}, err), 1);
  EXPECT_NE(err.find("S/seqinfo.ini: key 'imHeight'"), std::string::npos) << err;
  EXPECT_NE(err.find("'tall'"), std::string::npos) << err;
  fs::remove_all(root);
}

TEST(TrackCommand, MotRootTracksEverySequenceOfTheSeqmap) {
  const fs::path root = fs::path(::testing::TempDir()) / "twinsight_track_mot_root_test";
  fs::remove_all(root);
  write_sequence(root / "mot", "A", "[Sequence]\nframeRate=25\nimWidth=640\nimHeight=480\n");
  write_sequence(root / "mot", "B", "[Sequence]\nframeRate=7\nimWidth=320\nimHeight=240\n");
  write_sequence(root / "mot", "C", "[Sequence]\nframeRate=25\nimWidth=640\nimHeight=480\n");
  std::ofstream(root / "map.txt") << "name\nA\nB\n";
  std::string err;
  ASSERT_EQ(run_err({"track", "--mot-root", (root / "mot").string(), "--seqmap",
                     (root / "map.txt").string(), "--out-dir", (root / "res").string(), "--config",
                     std::string(TWINSIGHT_SOURCE_DIR) + "/config/track_mot.yaml"},
                    err),
            0)
      << err;
  EXPECT_NE(err.find("7 fps, 320x240"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(root / "res" / "A.txt"));
  EXPECT_TRUE(fs::exists(root / "res" / "B.txt"));
  EXPECT_FALSE(fs::exists(root / "res" / "C.txt"));  // not in the seqmap
  ASSERT_EQ(
      run_err({"track", "--seq", (root / "mot" / "B").string(), "--out", (root / "B.txt").string(),
               "--config", std::string(TWINSIGHT_SOURCE_DIR) + "/config/track_mot.yaml"},
              err),
      0);
  EXPECT_EQ(read_file(root / "res" / "B.txt"), read_file(root / "B.txt"));
  EXPECT_NE(read_file(root / "res" / "A.txt"), read_file(root / "res" / "B.txt"));

  std::string out;
  EXPECT_EQ(
      run({"track", "--mot-root", (root / "mot").string(), "--out", (root / "x.txt").string()},
          out),
      2);  // --mot-root takes --out-dir
  fs::remove_all(root / "mot" / "C" / "seqinfo.ini");
  EXPECT_EQ(run_err({"track", "--mot-root", (root / "mot").string(), "--out-dir",
                     (root / "res2").string()},
                    err),
            1);
  EXPECT_NE(err.find("C/seqinfo.ini: no such file"), std::string::npos) << err;
  fs::remove_all(root);
}

}  // namespace
}  // namespace twinsight::tools
