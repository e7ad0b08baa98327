// The command lines of the `twinsight` subcommands through tools_main(): generated --help,
// bad numbers named with exit 2, --json that parses back with the figures of the text.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "twinsight/tools/main.hpp"

namespace twinsight::tools {
namespace {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string out, err;
};

/// Runs `twinsight args...`, stdout and stderr captured.
Result run(std::vector<std::string> args) {
  args.insert(args.begin(), "twinsight");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  Result r;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  r.rc = tools_main(static_cast<int>(argv.size()), argv.data());
  std::fflush(stdout);
  std::fflush(stderr);
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

std::string data(const std::string& path) { return std::string(TWINSIGHT_TEST_DATA_DIR) + "/" + path; }

const std::vector<std::string> kCommands = {
#define TWINSIGHT_COMMAND(name, function, help) #name,
#include "twinsight/tools/commands.def"
#undef TWINSIGHT_COMMAND
};

TEST(CliHelp, EverySubcommandPrintsItsGeneratedHelpAndExitsZero) {
  ASSERT_GE(kCommands.size(), 19U);
  for (const std::string& c : kCommands) {
    const Result r = run({c, "--help"});
    EXPECT_EQ(r.rc, 0) << c << ": " << r.err;
    EXPECT_NE(r.out.find("Usage: twinsight " + c), std::string::npos) << c << ": " << r.out;
    EXPECT_NE(r.out.find("--help"), std::string::npos) << c;
    EXPECT_TRUE(r.err.empty()) << c << ": " << r.err;
  }
}

TEST(CliHelp, DefaultsComeFromTheVariables) {
  const Result bench = run({"bench", "--help"});
  EXPECT_NE(bench.out.find("data/models/detector_baseline.yml"), std::string::npos) << bench.out;
  const Result flood = run({"flood", "--help"});
  EXPECT_NE(flood.out.find("17001"), std::string::npos) << flood.out;
  EXPECT_NE(flood.out.find("127.0.0.1"), std::string::npos) << flood.out;
}

TEST(CliHelp, DispatcherKeepsItsHelpAndUnknownCommand) {
  const Result help = run({"--help"});
  EXPECT_EQ(help.rc, 0);
  EXPECT_NE(help.out.find("usage: twinsight <command>"), std::string::npos);
  const Result unknown = run({"frobnicate"});
  EXPECT_EQ(unknown.rc, 2);
  EXPECT_NE(unknown.err.find("unknown command 'frobnicate'"), std::string::npos) << unknown.err;
}

TEST(CliErrors, BadNumbersExitTwoNamingTheFlag) {
  const std::vector<std::vector<std::string>> lines = {
      {"bench", "--seq", "S", "--frames", "0"},
      {"benchmark", "--random", "100000"},
      {"benchmark", "--jobs", "two"},
      {"detect", "--image", "a.png", "--stride", "0"},
      {"detect", "--image", "a.png", "--scale", "9"},
      {"eval", "--seq", "S", "--frames", "ten"},
      {"eval-mot", "a", "b", "--iou", "1.5"},
      {"eval-mot", "a", "b", "--decimals", "9"},
      {"flood", "--port", "70000"},
      {"foot-replay", "--seq", "S", "--boxes", "B", "--tolerance-px", "-1"},
      {"label-export", "--rec", "R", "--out", "O", "--every", "0"},
      {"listen", "--key", "K", "--port", "0"},
      {"record-seq", "--seq", "S", "--out", "O", "--max-size-mb", "0.5"},
      {"replay", "--rec", "R", "--frames", "x"},
      {"sim", "--random", "--seed", "1", "--out", "O", "--every", "0"},
      {"sim", "--random", "--seed", "1", "--out", "O", "--size", "32x20"},
      {"track", "--det", "D", "--out", "O", "--fps", "0"},
      {"track", "--det", "D", "--out", "O", "--size", "640by480"},
      {"train-detector", "--out", "M", "--stages", "0"},
      {"train-heading", "--data", "S", "--out", "M", "--folds", "1"},
      {"train-heading", "--data", "S", "--out", "M", "--every", "0"},
      {"train-heading", "--data", "S", "--out", "M", "--log2c", "9:1:2"},
  };
  for (const auto& line : lines) {
    const std::string flag = line[line.size() - 2];
    const Result r = run(line);
    EXPECT_EQ(r.rc, 2) << line[0] << " " << flag << ": " << r.err;
    // The first line is the message (the help follows, which names every flag).
    const std::string first = r.err.substr(0, r.err.find('\n'));
    EXPECT_EQ(first.rfind("twinsight " + line[0] + ": ", 0), 0U) << first;
    EXPECT_NE(first.find(flag), std::string::npos) << line[0] << " " << flag << ": " << first;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(CliErrors, MissingRequiredAndUnknownArgumentsExitTwo) {
  EXPECT_EQ(run({"check-config"}).rc, 2);
  EXPECT_EQ(run({"plot-soak"}).rc, 2);
  EXPECT_EQ(run({"nimbro-dump"}).rc, 2);
  EXPECT_EQ(run({"nimbro-dump", "a.jsonl", "b.jsonl"}).rc, 2);
  const Result r = run({"eval", "--frobnicate"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.substr(0, r.err.find('\n')).find("--frobnicate"), std::string::npos) << r.err;
  EXPECT_EQ(run({"eval"}).rc, 2);  // neither --seq nor --mot
}

/// The value of the "key=value" field of the counter lines of nimbro-dump (-1: none).
long long field(const std::string& text, const std::string& key) {
  for (const char* before : {" ", "\n"}) {
    const auto at = text.find(before + key + "=");
    if (at != std::string::npos) return std::stoll(text.substr(at + key.size() + 2));
  }
  return -1;
}

TEST(CliJson, NimbroDumpJsonHasTheCountersOfTheText) {
  for (const char* file : {"nimbro/robot_heading_plain.jsonl", "nimbro/joint_state_plain.jsonl",
                           "nimbro/large_fragmented.jsonl"}) {
    const Result text = run({"nimbro-dump", data(file)});
    const Result js = run({"nimbro-dump", "--json", data(file)});
    ASSERT_EQ(text.rc, 0) << text.err;
    ASSERT_EQ(js.rc, 0) << js.err;
    const nlohmann::json j = nlohmann::json::parse(js.out);
    EXPECT_EQ(j.at("file"), data(file));
    for (const char* key : {"datagrams", "reassembled", "robot_headings", "bad_header",
                            "dropped_duplicate", "counter_resets"}) {
      EXPECT_EQ(j.at(key).get<long long>(), field(text.out, key)) << file << " " << key;
    }
    EXPECT_EQ(j.at("messages").size(), j.at("reassembled").get<std::size_t>()) << file;
    const Result quiet = run({"nimbro-dump", "--json", "--quiet", data(file)});
    EXPECT_FALSE(nlohmann::json::parse(quiet.out).contains("messages"));
  }
  const nlohmann::json h =
      nlohmann::json::parse(run({"nimbro-dump", "--json", data("nimbro/robot_heading_plain.jsonl")}).out);
  ASSERT_FALSE(h.at("messages").empty());
  EXPECT_TRUE(h.at("messages").at(0).contains("heading"));
}

TEST(CliJson, MotSensitivityJsonHasTheRowsOfTheText) {
  const Result text = run({"mot-sensitivity"});
  const Result js = run({"mot-sensitivity", "--json"});
  ASSERT_EQ(text.rc, 0) << text.err;
  ASSERT_EQ(js.rc, 0) << js.err;
  const nlohmann::json rows = nlohmann::json::parse(js.out).at("rows");
  std::istringstream lines(text.out);
  std::string line;
  std::size_t i = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(i, rows.size());
    char buf[128];
    std::snprintf(buf, sizeof buf, "%-28s Campus %.1f  Stadtmitte %.1f",
                  rows[i].at("config").get<std::string>().c_str(),
                  rows[i].at("mota_tud_campus_pct").get<double>(),
                  rows[i].at("mota_tud_stadtmitte_pct").get<double>());
    EXPECT_EQ(line, buf);
    ++i;
  }
  EXPECT_EQ(i, rows.size());
  EXPECT_GT(i, 10U);
}

/// The value after "KEY " on its own line of `text` (-1 when absent).
double value_of(const std::string& text, const std::string& key) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(key + " ", 0) == 0) return std::stod(line.substr(key.size() + 1));
  }
  return -1.0;
}

TEST(CliJson, DetectEvalJsonHasTheFiguresOfTheText) {
  const fs::path root = fs::path(::testing::TempDir()) / "twinsight_cli_detect_json_test";
  fs::remove_all(root);
  fs::create_directories(root);
  cv::imwrite((root / "field.png").string(), cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 140, 40)));
  const std::string csv = (root / "labels.csv").string();
  std::ofstream(csv) << "image_path,x,y,w,h,label\n"
                     << (root / "field.png").string() << ",100,60,40,90,robot\n"
                     << (root / "missing.png").string() << ",10,10,30,60,robot\n";
  const Result text = run({"detect", "--eval", csv, "--quiet"});
  const Result js = run({"detect", "--eval", csv, "--quiet", "--json"});
  EXPECT_EQ(text.rc, 1) << text.err;  // one photo unreadable
  EXPECT_EQ(js.rc, 1) << js.err;
  const nlohmann::json j = nlohmann::json::parse(js.out);
  for (const char* key : {"photos", "robots", "detected", "recall", "false_positives",
                          "precision", "ap_iou50", "unreadable_photos", "robots_h80_up"}) {
    ASSERT_TRUE(j.contains(key)) << key << ": " << js.out;
    EXPECT_NEAR(j.at(key).get<double>(), value_of(text.out, key), 1e-4) << key;
  }
  EXPECT_EQ(j.at("unreadable_photos"), 1);
  EXPECT_FALSE(j.contains("detections"));  // --quiet
  const Result boxes = run({"detect", "--eval", csv, "--json"});
  EXPECT_TRUE(nlohmann::json::parse(boxes.out).at("detections").is_array());
  fs::remove_all(root);
}

TEST(CliJson, DetectSequenceEvalJsonHasTheFiguresOfTheText) {
  const fs::path root = fs::path(::testing::TempDir()) / "twinsight_cli_detect_seq_json_test";
  fs::remove_all(root);
  const std::string seq = (root / "seq").string();
  ASSERT_EQ(run({"sim", "--random", "--seed", "200401", "--frames", "2", "--size", "320x180",
                 "--out", seq})
                .rc,
            0);
  const Result text = run({"detect", "--data", seq, "--eval", "--quiet"});
  const Result js = run({"detect", "--data", seq, "--eval", "--quiet", "--json"});
  ASSERT_EQ(text.rc, 0) << text.err;
  ASSERT_EQ(js.rc, 0) << js.err;
  const nlohmann::json j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j.at("frames"), 2);
  for (const char* key : {"frames", "eligible_robots", "detected", "detection_rate",
                          "false_positives", "fallen_robot_frames"}) {
    ASSERT_TRUE(j.contains(key)) << key << ": " << js.out;
    EXPECT_NEAR(j.at(key).get<double>(), value_of(text.out, key), 1e-4) << key;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace twinsight::tools
