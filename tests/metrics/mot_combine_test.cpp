// COMBINED over sequences (TrackEval's combine_sequences) and the MT/PT/ML conventions.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "twinsight/metrics/mot_metrics.hpp"

namespace twinsight::metrics {
namespace {

std::string seq_path(const std::string& seq, const std::string& file) {
  return std::string(TWINSIGHT_TEST_DATA_DIR) + "/motchallenge/" + seq + "/" + file;
}

MotRow box(int frame, int id, double l, double t = 0.0) {
  MotRow r;
  r.frame = frame;
  r.id = id;
  r.left_px = l;
  r.top_px = t;
  r.width_px = 10;
  r.height_px = 10;
  return r;
}

// MOT16/17 ground truth row: consider flag, class, visibility.
MotRow gt16(int frame, int id, double l, int consider, int cls, double vis) {
  MotRow r = box(frame, id, l);
  r.conf = consider;
  r.object_class = cls;
  r.visibility = vis;
  r.columns = 9;
  return r;
}

// A: one object, one frame, tracked exactly: per alpha TP 1, FN 0, FP 0, AssA 1 -> HOTA 1.
// B: one object over frames 1..3, tracked (exactly) in frame 1 only: TP 1, FN 2, FP 0,
//    DetA 1/3, AssA 1 * (1 / (3 + 1 - 1)) / 1 = 1/3 -> HOTA 1/3.
// Mean of HOTA: 2/3. Combined: TP 2, FN 2 -> DetA 1/2; AssA (1 * 1 + 1/3 * 1) / 2 = 2/3;
// HOTA sqrt(1/2 * 2/3) = sqrt(1/3).
std::vector<SequenceReport> two_sequences() {
  const SequenceReport a = evaluate_sequence("A", {box(1, 1, 0)}, {box(1, 7, 0)});
  const SequenceReport b =
      evaluate_sequence("B", {box(1, 1, 0), box(2, 1, 5), box(3, 1, 10)}, {box(1, 9, 0)});
  return {a, b};
}

TEST(MotCombine, HandExampleIsNotTheMeanOfHota) {
  const std::vector<SequenceReport> seqs = two_sequences();
  EXPECT_NEAR(seqs[0].hota.hota, 1.0, 1e-12);
  EXPECT_NEAR(seqs[1].hota.hota, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(seqs[1].hota.deta, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(seqs[1].hota.assa, 1.0 / 3.0, 1e-12);

  const SequenceReport c = combine_reports(seqs);
  EXPECT_EQ(c.name, "COMBINED");
  for (int a = 0; a < kHotaAlphas; ++a) {
    EXPECT_EQ(c.hota.tp_alpha[a], 2);
    EXPECT_EQ(c.hota.fn_alpha[a], 2);
    EXPECT_EQ(c.hota.fp_alpha[a], 0);
  }
  EXPECT_NEAR(c.hota.deta, 0.5, 1e-12);
  EXPECT_NEAR(c.hota.assa, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.hota.hota, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_NEAR(c.hota.loca, 1.0, 1e-12);
  const double mean_hota = (seqs[0].hota.hota + seqs[1].hota.hota) / 2.0;
  EXPECT_GT(std::abs(c.hota.hota - mean_hota), 0.05);
  // CLEAR from the summed counts: TP 2, FN 2 of 4 ground-truth boxes.
  EXPECT_EQ(c.mot.counts.num_matches, 2);
  EXPECT_EQ(c.mot.counts.num_misses, 2);
  EXPECT_NEAR(c.mot.mota, 0.5, 1e-12);
  EXPECT_NEAR(c.mot.recall, 0.5, 1e-12);
}

// A: one object over frames 1..2, each hypothesis box 1 px to the right: IoU 90/110,
//    distance 2/11 per match; MOTA 1, MOTP 2/11, IDF1 1.
// B: one object in frame 1 matched exactly, the same hypothesis id again in frame 2
//    with no object (FP): MOTA 1 - 1/1 = 0, MOTP 0, IDF1 2 * 1 / (1 + 2) = 2/3.
// Means: MOTA 1/2, MOTP 1/11, IDF1 5/6. Summed counts: 3 objects, 3 matches, 1 FP,
// distance 4/11, IDTP 3 of 3 objects and 4 predictions: MOTA 2/3, MOTP 4/33, IDF1 6/7.
TEST(MotCombine, ClearAndIdentityFromSummedCountsNotMeans) {
  const SequenceReport a =
      evaluate_sequence("A", {box(1, 1, 0), box(2, 1, 0)}, {box(1, 4, 1), box(2, 4, 1)});
  const SequenceReport b = evaluate_sequence("B", {box(1, 1, 0)}, {box(1, 9, 0), box(2, 9, 0)});
  EXPECT_NEAR(a.mot.mota, 1.0, 1e-12);
  EXPECT_NEAR(a.mot.motp, 2.0 / 11.0, 1e-12);
  EXPECT_NEAR(b.mot.mota, 0.0, 1e-12);
  EXPECT_NEAR(b.mot.idf1, 2.0 / 3.0, 1e-12);

  const SequenceReport c = combine_reports({a, b});
  EXPECT_NEAR(c.mot.mota, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.mot.motp, 4.0 / 33.0, 1e-12);
  EXPECT_NEAR(c.mot.idf1, 6.0 / 7.0, 1e-12);
  EXPECT_EQ(c.mot.counts.idtp, 3);
  EXPECT_EQ(c.mot.counts.num_false_positives, 1);
  EXPECT_GT(std::abs(c.mot.mota - (a.mot.mota + b.mot.mota) / 2.0), 0.1);
  EXPECT_GT(std::abs(c.mot.idf1 - (a.mot.idf1 + b.mot.idf1) / 2.0), 0.01);
}

TEST(MotCombine, OneSequenceCombinesToItself) {
  const SequenceReport rep =
      evaluate_sequence("TUD-Campus", read_mot_file(seq_path("TUD-Campus", "gt.txt")),
                        read_mot_file(seq_path("TUD-Campus", "tracker_result.txt")));
  const SequenceReport c = combine_reports({rep});
  EXPECT_NEAR(c.hota.hota, rep.hota.hota, 1e-12);
  EXPECT_NEAR(c.hota.deta, rep.hota.deta, 1e-12);
  EXPECT_NEAR(c.hota.assa, rep.hota.assa, 1e-12);
  EXPECT_NEAR(c.hota.loca, rep.hota.loca, 1e-12);
  EXPECT_DOUBLE_EQ(c.mot.mota, rep.mot.mota);
}

TEST(MotCombine, TudCombinedFromPerAlphaCounts) {
  std::vector<SequenceReport> reps;
  for (const char* s : {"TUD-Campus", "TUD-Stadtmitte"}) {
    reps.push_back(evaluate_sequence(s, read_mot_file(seq_path(s, "gt.txt")),
                                     read_mot_file(seq_path(s, "tracker_result.txt"))));
  }
  const SequenceReport c = combine_reports(reps);
  double deta = 0.0;
  for (int a = 0; a < kHotaAlphas; ++a) {
    const int tp = reps[0].hota.tp_alpha[a] + reps[1].hota.tp_alpha[a];
    const int all = tp + reps[0].hota.fn_alpha[a] + reps[1].hota.fn_alpha[a] +
                    reps[0].hota.fp_alpha[a] + reps[1].hota.fp_alpha[a];
    deta += static_cast<double>(tp) / all / kHotaAlphas;
    // Every ground-truth box is a TP or an FN at each alpha.
    EXPECT_EQ(c.hota.tp_alpha[a] + c.hota.fn_alpha[a], c.mot.counts.num_objects);
  }
  EXPECT_NEAR(c.hota.deta, deta, 1e-12);
  // The summed CLEAR counts give the README's overall row.
  EXPECT_NEAR(c.mot.mota, .555116, 1e-3);
  EXPECT_EQ(c.mot.counts.num_misses, 602);
  // Combined HOTA lies between the sequences' values (both near 0.39-0.40).
  EXPECT_GT(c.hota.hota, 0.385);
  EXPECT_LT(c.hota.hota, 0.405);
}

TEST(MtConvention, Boundaries) {
  using enum TrackCoverage;
  constexpr auto kDev = MtConvention::kDevkit;
  constexpr auto kMm = MtConvention::kMotmetrics;
  EXPECT_EQ(classify_track(4, 5, 100, kDev), kPartiallyTracked);  // r = 0.8: PT first
  EXPECT_EQ(classify_track(4, 5, 100, kMm), kMostlyTracked);
  EXPECT_EQ(classify_track(5, 6, 100, kDev), kMostlyTracked);
  EXPECT_EQ(classify_track(1, 5, 100, kDev), kPartiallyTracked);  // r = 0.2
  EXPECT_EQ(classify_track(1, 5, 100, kMm), kPartiallyTracked);
  EXPECT_EQ(classify_track(1, 6, 100, kDev), kMostlyLost);
  EXPECT_EQ(classify_track(0, 6, 0, kMm), kMostlyLost);
  // F (last result frame) < the trajectory's frame count: no PT; r >= 0.8 is MT.
  EXPECT_EQ(classify_track(3, 6, 5, kDev), kNone);
  EXPECT_EQ(classify_track(4, 5, 4, kDev), kMostlyTracked);
  EXPECT_EQ(classify_track(3, 6, 5, kMm), kPartiallyTracked);
}

// Ground truth (MOT16 columns) over frames 1..5:
//   id 1 pedestrian, matched in frames 1..4, its frame-5 box off target (an FP, and
//        the result's last frame F = 5)             -> r = 4/5
//   id 2 pedestrian, frame 5 at visibility 0.1 (< 0.5), matched in 1..4 and a result
//        box on the frame-5 row (removed with it)      -> r = 4/4
//   id 3 distractor (class 8) with a result box on it  -> neither GT nor FP
//   id 4 pedestrian not considered (flag 0)            -> ignored
std::vector<MotRow> mot16_gt() {
  std::vector<MotRow> gt;
  for (int f = 1; f <= 5; ++f) {
    gt.push_back(gt16(f, 1, 0, 1, 1, 1.0));
    gt.push_back(gt16(f, 2, 100, 1, 1, f == 5 ? 0.1 : 1.0));
    gt.push_back(gt16(f, 3, 200, 1, 8, 1.0));
    gt.push_back(gt16(f, 4, 300, 0, 1, 1.0));
  }
  return gt;
}

std::vector<MotRow> mot16_result() {
  std::vector<MotRow> res;
  for (int f = 1; f <= 5; ++f) {
    res.push_back(box(f, 11, f <= 4 ? 0 : 500));
    res.push_back(box(f, 12, 100));
    res.push_back(box(f, 13, 200));
  }
  return res;
}

TEST(MtConvention, DevkitOnMot16CountsEvaluatedFramesOnly) {
  MotEvalOptions opt;
  opt.min_visibility = 0.5;
  const SequenceReport dev = evaluate_sequence("m16", mot16_gt(), mot16_result(), opt);
  EXPECT_EQ(dev.mt_convention, MtConvention::kDevkit);  // the default
  const MotCounts& c = dev.mot.counts;
  EXPECT_EQ(c.num_unique_objects, 2);
  EXPECT_EQ(c.num_objects, 9);  // 5 + 4 evaluated rows
  EXPECT_EQ(c.num_false_positives, 1);
  EXPECT_EQ(c.num_misses, 1);
  EXPECT_EQ(c.mostly_tracked, 1);     // id 2: 4 of its 4 evaluated frames
  EXPECT_EQ(c.partially_tracked, 1);  // id 1: exactly 80 %
  EXPECT_EQ(c.mostly_lost, 0);

  opt.mt_convention = MtConvention::kMotmetrics;
  const SequenceReport mm = evaluate_sequence("m16", mot16_gt(), mot16_result(), opt);
  EXPECT_EQ(mm.mt_convention, MtConvention::kMotmetrics);
  EXPECT_EQ(mm.mot.counts.mostly_tracked, 2);
  EXPECT_EQ(mm.mot.counts.partially_tracked, 0);
  EXPECT_EQ(mm.mot.counts.num_misses, 1);  // only MT/PT/ML differ
}

TEST(MtConvention, DevkitLeavesUnclassifiedWhenResultEndsEarly) {
  // One trajectory of 6 frames, tracked in 1..3 (r = 0.5); the result ends at frame 3.
  std::vector<MotRow> gt;
  for (int f = 1; f <= 6; ++f) gt.push_back(box(f, 1, 0));
  const std::vector<MotRow> res = {box(1, 5, 0), box(2, 5, 0), box(3, 5, 0)};
  MotEvalOptions opt;
  opt.mt_convention = MtConvention::kDevkit;
  const MotCounts d = count_mot(gt, res, opt);
  EXPECT_EQ(d.num_unique_objects, 1);
  EXPECT_EQ(d.mostly_tracked + d.partially_tracked + d.mostly_lost, 0);
  opt.mt_convention = MtConvention::kMotmetrics;
  EXPECT_EQ(count_mot(gt, res, opt).partially_tracked, 1);
}

TEST(MtConvention, DevkitReproducesItsTudValues) {
  // The devkit's README output: TUD-Campus MT 1 PT 6 ML 1, TUD-Stadtmitte 5 4 1.
  struct Row {
    const char* seq;
    int mt, pt, ml;
  };
  for (const Row& r : {Row{"TUD-Campus", 1, 6, 1}, Row{"TUD-Stadtmitte", 5, 4, 1}}) {
    MotEvalOptions opt;
    opt.mt_convention = MtConvention::kDevkit;
    const SequenceReport rep =
        evaluate_sequence(r.seq, read_mot_file(seq_path(r.seq, "gt.txt")),
                          read_mot_file(seq_path(r.seq, "tracker_result.txt")), opt);
    SCOPED_TRACE(r.seq);
    EXPECT_EQ(rep.mot.counts.mostly_tracked, r.mt);
    EXPECT_EQ(rep.mot.counts.partially_tracked, r.pt);
    EXPECT_EQ(rep.mot.counts.mostly_lost, r.ml);
  }
}

}  // namespace
}  // namespace twinsight::metrics
