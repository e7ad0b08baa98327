#include "twinsight/metrics/mot_metrics.hpp"

#include <gtest/gtest.h>

#include <string>

namespace twinsight::metrics {
namespace {

std::string seq_path(const std::string& seq, const std::string& file) {
  return std::string(TWINSIGHT_TEST_DATA_DIR) + "/motchallenge/" + seq + "/" + file;
}

struct Expected {
  const char* seq;
  double idf1, idp, idr, rcll, prcn;
  int gt, mt, pt, ml, fp, fn, idsw, frag;
  double mota, motp;
  double hota, deta, assa;
};

// tests/data/motchallenge/README.md (py-motmetrics test_motchallenge_files, test_hota).
constexpr Expected kExpected[] = {
    {"TUD-Campus", .557659, .729730, .451253, .582173, .941441, 8, 1, 6, 1, 13, 150, 7, 7, .526462,
     .277201, 0.391397, 0.418047, 0.369121},
    {"TUD-Stadtmitte", .644619, .819760, .531142, .608997, .939920, 10, 5, 4, 1, 45, 452, 7, 6,
     .564014, .345904, 0.397849, 0.392268, 0.408841},
};

void expect_summary(const MotSummary& s, const Expected& e) {
  constexpr double kTol = 1e-3;
  EXPECT_NEAR(s.idf1, e.idf1, kTol);
  EXPECT_NEAR(s.idp, e.idp, kTol);
  EXPECT_NEAR(s.idr, e.idr, kTol);
  EXPECT_NEAR(s.recall, e.rcll, kTol);
  EXPECT_NEAR(s.precision, e.prcn, kTol);
  EXPECT_EQ(s.counts.num_unique_objects, e.gt);
  EXPECT_EQ(s.counts.mostly_tracked, e.mt);
  EXPECT_EQ(s.counts.partially_tracked, e.pt);
  EXPECT_EQ(s.counts.mostly_lost, e.ml);
  EXPECT_EQ(s.counts.num_false_positives, e.fp);
  EXPECT_EQ(s.counts.num_misses, e.fn);
  EXPECT_EQ(s.counts.num_switches, e.idsw);
  EXPECT_EQ(s.counts.num_fragmentations, e.frag);
  EXPECT_NEAR(s.mota, e.mota, kTol);
  EXPECT_NEAR(s.motp, e.motp, kTol);
}

class MotParity : public ::testing::TestWithParam<Expected> {};

TEST_P(MotParity, ReproducesPublishedValues) {
  const Expected& e = GetParam();
  const auto gt = read_mot_file(seq_path(e.seq, "gt.txt"));
  const auto res = read_mot_file(seq_path(e.seq, "tracker_result.txt"));
  EXPECT_EQ(detect_gt_format(gt), GtFormat::kMot15);
  const SequenceReport rep = evaluate_sequence(e.seq, gt, res);
  SCOPED_TRACE(e.seq);
  expect_summary(rep.mot, e);
  EXPECT_NEAR(rep.hota.hota, e.hota, 1e-3);
  EXPECT_NEAR(rep.hota.deta, e.deta, 1e-3);
  EXPECT_NEAR(rep.hota.assa, e.assa, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Tud, MotParity, ::testing::ValuesIn(kExpected), [](const auto& info) {
  std::string n = info.param.seq;
  std::erase(n, '-');
  return n;
});

TEST(MotParityOverall, SummedCountsMatchOverallRow) {
  MotCounts total;
  for (const Expected& e : kExpected) {
    total += count_mot(read_mot_file(seq_path(e.seq, "gt.txt")),
                       read_mot_file(seq_path(e.seq, "tracker_result.txt")));
  }
  const Expected overall{"overall", .624296, .799176, .512211, .602640, .940268, 18, 6, 10, 2,
                         58,        602,     14,      13,      .555116, .330177, 0,  0, 0};
  expect_summary(summarize(total), overall);
}

MotRow box(int frame, int id, double l, double t, double w = 10, double h = 10) {
  MotRow r;
  r.frame = frame;
  r.id = id;
  r.left_px = l;
  r.top_px = t;
  r.width_px = w;
  r.height_px = h;
  return r;
}

TEST(MotMetrics, PerfectTrackingScoresOne) {
  std::vector<MotRow> gt;
  for (int f = 1; f <= 5; ++f) {
    gt.push_back(box(f, 1, f * 2.0, 0));
    gt.push_back(box(f, 2, 100, f * 3.0));
  }
  std::vector<MotRow> res = gt;
  for (auto& r : res) r.id += 10;
  const SequenceReport rep = evaluate_sequence("s", gt, res);
  EXPECT_DOUBLE_EQ(rep.mot.mota, 1.0);
  EXPECT_DOUBLE_EQ(rep.mot.motp, 0.0);
  EXPECT_DOUBLE_EQ(rep.mot.idf1, 1.0);
  EXPECT_EQ(rep.mot.counts.mostly_tracked, 2);
  EXPECT_NEAR(rep.hota.hota, 1.0, 1e-12);
}

TEST(MotMetrics, CountsSwitchFragmentationAndFalsePositive) {
  std::vector<MotRow> gt;
  std::vector<MotRow> res;
  for (int f = 1; f <= 6; ++f) gt.push_back(box(f, 1, 0, 0));
  res.push_back(box(1, 7, 0, 0));
  res.push_back(box(2, 7, 0, 0));
  // frame 3 missed -> fragmentation
  res.push_back(box(4, 8, 0, 0));  // new id -> switch
  res.push_back(box(5, 8, 0, 0));
  res.push_back(box(6, 8, 0, 0));
  res.push_back(box(6, 9, 50, 50));  // false positive
  const MotCounts c = count_mot(gt, res);
  EXPECT_EQ(c.num_matches, 5);
  EXPECT_EQ(c.num_misses, 1);
  EXPECT_EQ(c.num_switches, 1);
  EXPECT_EQ(c.num_fragmentations, 1);
  EXPECT_EQ(c.num_false_positives, 1);
  EXPECT_EQ(c.idtp, 3);  // id 8 overlaps 3 frames
}

TEST(MotMetrics, IouThresholdIsInclusive) {
  // Two 10x10 boxes shifted so that IoU = 1/3 (< 0.5) and IoU = 0.5 exactly.
  EXPECT_NEAR(box_iou(box(1, 1, 0, 0), box(1, 2, 5, 0)), 1.0 / 3.0, 1e-12);
  const MotRow a = box(1, 1, 0, 0, 30, 10);
  const MotRow b = box(1, 2, 0, 0, 15, 10);
  EXPECT_DOUBLE_EQ(box_iou(a, b), 0.5);
  const MotCounts c = count_mot({a}, {b});
  EXPECT_EQ(c.num_matches, 1);
}

TEST(MotIo, ParsesAndRoundTrips) {
  const auto rows = parse_mot("1,3,10.5,20,30,40,0.9,-1,-1,-1\n\n2 4 1 2 3 4 1 -1 -1 -1\n", "x");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].frame, 1);
  EXPECT_EQ(rows[0].id, 3);
  EXPECT_DOUBLE_EQ(rows[0].left_px, 10.5);
  EXPECT_DOUBLE_EQ(rows[1].height_px, 4.0);
  const auto back = parse_mot(format_mot(rows), "y");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].conf, 0.9);
  EXPECT_THROW(parse_mot("1,2,3\n", "bad.txt"), MotIoError);
  EXPECT_THROW(parse_mot("1,2,a,4,5,6\n", "bad.txt"), MotIoError);
  EXPECT_THROW(read_mot_file("/nonexistent/file.txt"), MotIoError);
}

TEST(MotIo, Mot16DistractorsAndIgnoredGtAreRemoved) {
  // MOT16 gt: frame,id,l,t,w,h,consider,class,visibility
  const auto gt = parse_mot(
      "1,1,0,0,10,10,1,1,1.0\n"     // pedestrian
      "1,2,100,0,10,10,1,8,1.0\n"   // distractor
      "1,3,200,0,10,10,0,1,1.0\n",  // not considered
      "gt");
  ASSERT_EQ(detect_gt_format(gt), GtFormat::kMot16);
  std::vector<MotRow> res = {box(1, 5, 0, 0), box(1, 6, 100, 0), box(1, 7, 300, 0)};
  std::vector<MotRow> g = gt;
  preprocess_mot16(g, res, {});
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].id, 1);
  ASSERT_EQ(res.size(), 2u);  // the box on the distractor is gone
  const SequenceReport rep = evaluate_sequence("m16", gt, {box(1, 5, 0, 0), box(1, 6, 100, 0)});
  EXPECT_EQ(rep.mot.counts.num_false_positives, 0);
  EXPECT_DOUBLE_EQ(rep.mot.mota, 1.0);
}

TEST(MotTable, HasHeaderRowsAndCombined) {
  const auto gt = read_mot_file(seq_path("TUD-Campus", "gt.txt"));
  const auto res = read_mot_file(seq_path("TUD-Campus", "tracker_result.txt"));
  const SequenceReport rep = evaluate_sequence("TUD-Campus", gt, res);
  const std::string t = format_table({rep, rep});
  EXPECT_NE(t.find("MOTA"), std::string::npos);
  EXPECT_NE(t.find("TUD-Campus"), std::string::npos);
  EXPECT_NE(t.find("COMBINED"), std::string::npos);
  EXPECT_NE(t.find("52.6"), std::string::npos);
}

}  // namespace
}  // namespace twinsight::metrics
