// Record -> replay -> eval of a synthetic sequence gives the same metrics
// (and the same per-frame output) as evaluating the sequence directly.
#include "twinsight/replay/replay.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "twinsight/detect/labels.hpp"
#include "twinsight/replay/label_export.hpp"
#include "twinsight/replay/sequence_recording.hpp"
#include "twinsight/sim/scenario.hpp"
#include "twinsight/sim/sequence_writer.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::replay {
namespace {
namespace fs = std::filesystem;

constexpr int kFrames = 30;

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Per process: ctest runs each test in its own process, in parallel.
    const std::string tag = std::to_string(::getpid());
    seq_dir_ = std::string(TWINSIGHT_BINARY_DIR) + "/replay_test_seq_" + tag;
    rec_dir_ = std::string(TWINSIGHT_BINARY_DIR) + "/replay_test_rec_" + tag;
    fs::remove_all(seq_dir_);
    fs::remove_all(rec_dir_);
    const sim::Scenario s =
        sim::load_scenario(std::string(TWINSIGHT_SOURCE_DIR) + "/config/scenarios/crossing.yaml");
    sim::World world(s, 4242);
    {
      sim::SequenceWriter writer(seq_dir_, world, 4242);
      for (int i = 0; i < kFrames; ++i) writer.write(world.step());
    }
    converted_ = record_sequence(seq_dir_, rec_dir_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(seq_dir_);
    fs::remove_all(rec_dir_);
  }
  static std::string seq_dir_, rec_dir_;
  static SequenceRecordingResult converted_;
};
std::string ReplayTest::seq_dir_, ReplayTest::rec_dir_;
SequenceRecordingResult ReplayTest::converted_;

void expect_same_table(const eval::Table1& a, const eval::Table1& b) {
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.eligible, b.eligible);
  EXPECT_EQ(a.detected, b.detected);
  EXPECT_EQ(a.false_positives, b.false_positives);
  EXPECT_EQ(a.foot_ok, b.foot_ok);
  EXPECT_EQ(a.heading_ok, b.heading_ok);
  EXPECT_EQ(a.heading_abs_error_sum_rad, b.heading_abs_error_sum_rad);
  EXPECT_EQ(a.ground_rel_errors, b.ground_rel_errors);
  EXPECT_EQ(a.id_frames, b.id_frames);
  EXPECT_EQ(a.id_frames_right, b.id_frames_right);
  EXPECT_EQ(a.id_switches, b.id_switches);
  EXPECT_EQ(a.id_labelled_frames, b.id_labelled_frames);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

// robots.csv equal, except that the broadcast heading crossed the wire as a float32
// (RobotHeading.heading): the heading column may differ in its last printed digit.
void expect_same_robots(const std::string& a, const std::string& b) {
  const auto la = split(a, '\n');
  const auto lb = split(b, '\n');
  ASSERT_EQ(la.size(), lb.size());
  ASSERT_GT(la.size(), 10U);
  int heading_differs = 0;
  for (std::size_t i = 0; i < la.size(); ++i) {
    const auto fa = split(la[i], ',');
    const auto fb = split(lb[i], ',');
    ASSERT_EQ(fa.size(), fb.size()) << la[i];
    for (std::size_t j = 0; j < fa.size(); ++j) {
      if (i > 0 && j == 7 && fa[j] != fb[j]) {
        ++heading_differs;
        EXPECT_NEAR(std::stod(fa[j]), std::stod(fb[j]), 1.5e-5) << la[i] << " vs " << lb[i];
      } else {
        EXPECT_EQ(fa[j], fb[j]) << "line " << i << ": " << la[i] << " vs " << lb[i];
      }
    }
  }
  std::printf("robots.csv: %zu rows equal; heading column differs in the 5th decimal in %d rows "
              "(float32 on the wire)\n", la.size() - 1, heading_differs);
}

TEST_F(ReplayTest, RecordingIsASequenceWithDatagramsInsteadOfHeadings) {
  EXPECT_EQ(converted_.state, record::RecorderState::kStopped);
  EXPECT_EQ(converted_.frames, kFrames);
  EXPECT_EQ(converted_.counters.frames_written, static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(converted_.messages, 30);
  EXPECT_EQ(converted_.counters.datagrams_written,
            static_cast<std::uint64_t>(converted_.datagrams));
  EXPECT_TRUE(fs::exists(rec_dir_ + "/datagrams.jsonl"));
  EXPECT_FALSE(fs::exists(rec_dir_ + "/headings.csv"));
  EXPECT_TRUE(fs::exists(rec_dir_ + "/gt.csv"));
}

TEST_F(ReplayTest, RecordReplayEvalEqualsDirectEval) {
  // Direct: the sequence itself, its headings.csv fed as in `twinsight eval`.
  const ReplayResult direct = replay_recording(seq_dir_, {}, {}, {});
  ASSERT_EQ(direct.headings, HeadingSource::kHeadingsCsv);
  ASSERT_TRUE(direct.scored);
  // Recorded: frames from the recorder's PNGs, headings decoded from the NimbRo datagrams.
  const ReplayResult replayed = replay_recording(rec_dir_, {}, {}, {});
  ASSERT_EQ(replayed.headings, HeadingSource::kDatagrams);
  EXPECT_EQ(replayed.decode.messages, converted_.messages);
  EXPECT_EQ(replayed.decode.dropped + replayed.decode.bad_message + replayed.decode.unknown_sender, 0);
  EXPECT_EQ(replayed.headings_fed, direct.headings_fed);
  ASSERT_TRUE(replayed.scored);
  EXPECT_EQ(direct.frames, kFrames);
  // The test can fail: the scene has robots to detect and identify.
  EXPECT_GT(direct.run.table.detected, 0);
  EXPECT_GT(direct.run.table.id_frames, 0);
  expect_same_table(direct.run.table, replayed.run.table);
  EXPECT_EQ(eval::format_json(direct.run.table, direct.run.mot),
            eval::format_json(replayed.run.table, replayed.run.mot));
  EXPECT_EQ(direct.tracklets_csv, replayed.tracklets_csv);
  expect_same_robots(direct.robots_csv, replayed.robots_csv);
  EXPECT_EQ(direct.mot_txt, replayed.mot_txt);
  // `twinsight eval` on the recording: eval's runner with the decoded datagrams.
  dataset::Sequence rec = dataset::load_sequence(rec_dir_);
  ASSERT_TRUE(record::load_datagram_headings(rec_dir_, rec, {}));
  const eval::RunResult evaluated = eval::run_sequence(rec, {}, {}, {}, {});
  expect_same_table(direct.run.table, evaluated.table);
}

TEST_F(ReplayTest, ReplayIsDeterministicAndWritesItsOutputs) {
  const ReplayResult a = replay_recording(rec_dir_, {}, {}, {});
  const ReplayResult b = replay_recording(rec_dir_, {}, {}, {});
  EXPECT_GT(a.tracklets_csv.size(), 100U);
  EXPECT_EQ(a.tracklets_csv, b.tracklets_csv);
  EXPECT_EQ(a.robots_csv, b.robots_csv);
  EXPECT_EQ(a.mot_txt, b.mot_txt);
  const std::string out =
      std::string(TWINSIGHT_BINARY_DIR) + "/replay_test_out_" + std::to_string(::getpid());
  fs::remove_all(out);
  write_replay_outputs(a, out);
  for (const char* f : {"tracklets.csv", "robots.csv", "mot.txt", "table1.md", "table1.json"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  fs::remove_all(out);
}

TEST_F(ReplayTest, LabelExportWritesTrainerLabelsWithBroadcastHeadings) {
  const std::string csv = rec_dir_ + "/labels.csv";
  const LabelExportResult r = export_labels(rec_dir_, csv, {}, {}, {});
  EXPECT_EQ(r.frames, kFrames);
  EXPECT_GT(r.boxes, 0);
  EXPECT_GT(r.from_broadcast, 0);  // identified robots carry their own heading
  EXPECT_EQ(r.boxes, r.from_broadcast + r.from_svm + r.from_truth + r.without_heading);
  {
    std::ofstream(csv) << r.csv;
  }
  const auto images = detect::load_csv_labels(csv);
  ASSERT_EQ(images.size(), static_cast<std::size_t>(kFrames));
  int boxes = 0;
  for (const auto& im : images) {
    EXPECT_FALSE(im.image().empty()) << im.path;
    boxes += static_cast<int>(im.robots.size());
  }
  EXPECT_EQ(boxes, r.boxes);
  const auto headings = detect::load_csv_heading_labels(csv);
  EXPECT_EQ(static_cast<int>(headings.size()), r.boxes - r.without_heading);

  // Simulated hand correction: every visible robot, with its true box.
  LabelExportOptions opt;
  opt.correct_with_truth = true;
  const LabelExportResult c = export_labels(rec_dir_, csv, {}, {}, opt);
  const dataset::Sequence seq = dataset::load_sequence(rec_dir_);
  int expected = 0;
  for (const auto& f : seq.truth) {
    for (const auto& t : f) {
      expected += t.visible_fraction >= opt.min_visible_fraction && t.box.height >= opt.min_box_h_px;
    }
  }
  EXPECT_EQ(c.boxes, expected);
  EXPECT_EQ(c.boxes, r.boxes - c.removed_by_truth + c.added_from_truth);
}

}  // namespace
}  // namespace twinsight::replay
