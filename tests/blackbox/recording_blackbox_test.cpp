// Black-box test of twinsightd's recording: the daemon renders the synthetic
// world live (sim: source, robots broadcasting NimbRo datagrams over loopback),
// records for a few seconds, and the recording replays through the tools.
// The daemon stops after a number of processed frames (--run-for-frames), not a time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <set>
#include <string>

#include "blackbox/proc.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/record/datagram_log.hpp"
#include "twinsight/replay/replay.hpp"

namespace {
namespace fs = std::filesystem;

TEST(RecordingBlackbox, DaemonRecordsFramesAndDatagramsThatReplay) {
  const fs::path dir =
      fs::temp_directory_path() / ("twinsight_bb_rec_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int port = 20000 + static_cast<int>(::getpid() % 20000);  // apart from other runs
  const std::string cfg = (dir / "twinsight.yaml").string();
  {
    std::ofstream f(cfg);
    f << "source:\n  uri: \"sim:crossing\"\n  on_end: stop\n"
      << "  sim: {heading_port: " << port << ", first_source_port: " << port + 1
      << ", paced: true}\n"
      << "camera: {height_m: 1.0, pitch_rad: 0.314159}\n"
      << "identifier: {robot_ids: [1, 2, 3]}\n"
      << "heading_receiver:\n  bind_address: 127.0.0.1\n  port: " << port << "\n  robots:\n";
    for (int i = 0; i < 3; ++i) {
      f << "    - {id: " << i + 1 << ", address: 127.0.0.1, port: " << port + 1 + i << "}\n";
    }
    f << "recording: {enabled: true, dir: " << (dir / "recs").string() << ", max_size_mb: 500}\n";
  }
  // 30 processed frames (about 1 s at the scenario's pace, longer on a slow or TSan build):
  // the run's end does not depend on the machine's speed.
  twinsight::blackbox::Proc d({TWINSIGHTD_PATH, "--config", cfg, "--run-for-frames", "30"});
  ASSERT_EQ(d.wait_exit(300), 0) << d.output();  // a hang guard only

  std::vector<fs::path> recs;
  for (const auto& e : fs::directory_iterator(dir / "recs")) recs.push_back(e.path());
  ASSERT_EQ(recs.size(), 1U);
  const std::string rec = recs[0].string();
  EXPECT_EQ(recs[0].filename().string().rfind("rec-", 0), 0U);
  const twinsight::dataset::Sequence seq = twinsight::dataset::load_sequence(rec);
  // Every processed frame is recorded unless the writer fell behind (counted as a drop).
  ASSERT_GT(seq.frames.size(), 5U) << d.output();
  EXPECT_FALSE(seq.load_frame(0).empty());
  EXPECT_TRUE(fs::exists(rec + "/camera.yaml"));
  const auto dgs = twinsight::record::read_datagram_log(rec + "/datagrams.jsonl");
  EXPECT_EQ(dgs.bad_lines, 0);
  twinsight::record::DecodeCounters c;
  const auto headings = twinsight::record::decode_datagrams(dgs.datagrams, {}, &c);
  EXPECT_GT(headings.size(), 10U);
  EXPECT_EQ(c.unknown_sender, 0);
  std::set<int> ids;
  for (const auto& h : headings) ids.insert(h.robot_id);
  EXPECT_EQ(ids, (std::set<int>{1, 2, 3}));
  std::ifstream meta(rec + "/meta.yaml");
  std::stringstream ss;
  ss << meta.rdbuf();
  EXPECT_NE(ss.str().find("state: stopped"), std::string::npos) << ss.str();

  // Replay it twice: same output. OpenCV's parallel loops off, as in twinsightd
  // (also keeps TBB's uninstrumented workers out of the TSan run).
  cv::setNumThreads(0);
  twinsight::replay::ReplayOptions opt;
  opt.max_frames = 20;
  const auto a = twinsight::replay::replay_recording(rec, {}, {}, opt);
  const auto b = twinsight::replay::replay_recording(rec, {}, {}, opt);
  EXPECT_EQ(a.headings, twinsight::replay::HeadingSource::kDatagrams);
  EXPECT_GT(a.frames, 5);
  EXPECT_EQ(a.tracklets_csv, b.tracklets_csv);
  EXPECT_EQ(a.robots_csv, b.robots_csv);
  fs::remove_all(dir);
}

}  // namespace
