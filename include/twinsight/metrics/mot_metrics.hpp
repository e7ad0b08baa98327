// MOTChallenge tracking metrics, computed the way py-motmetrics (CLEAR MOT,
// identity metrics) and TrackEval (HOTA) compute them, so that published
// numbers are reproducible (tests/data/motchallenge/README.md).
//
//  - Matching: box IoU; a ground-truth / hypothesis pair may match when
//    distance 1 - IoU <= 1 - iou_threshold (0.5 by default).
//  - CLEAR MOT: per frame, correspondences of the previous frame are kept when
//    still valid, the rest is assigned by min-cost (max-cardinality) Hungarian;
//    MOTA = 1 - (FN + FP + IDSW) / GT entries; MOTP = mean (1 - IoU) of matches.
//  - IDF1 / IDP / IDR: global one-to-one id matching maximising the number of
//    frames in which the matched ids overlap (IoU threshold as above).
//  - HOTA: mean over alpha = 0.05, 0.10, ..., 0.95 of sqrt(DetA * AssA).
//  - MT / PT / ML: by MtConvention (the MOTChallenge devkit's or py-motmetrics').
//  - Several sequences (combine_reports): as TrackEval's COMBINED_SEQ, from the
//    summed counts; AssA and LocA per alpha weighted by each sequence's TP.
// Pure functions; thread-compatible.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "twinsight/metrics/mot_io.hpp"

namespace twinsight::metrics {

/// How a ground-truth trajectory is called mostly tracked / partially tracked /
/// mostly lost, from r = (frames it is matched) / (its ground-truth frames),
/// both counted over the evaluated rows (after preprocess_mot16).
enum class MtConvention : std::uint8_t {
  /// The default, for every ground-truth format. The MOTChallenge devkit
  /// (CLEAR_MOT_HUN.m), tested in this order: ML if r < 0.2; PT if r <= 0.8
  /// and F >= n (F = the result's last frame, n = the trajectory's number of
  /// ground-truth frames); MT if r >= 0.8; else none of the three. So r = 0.8
  /// exactly is PT, and MT + PT + ML may be less than GT.
  kDevkit,
  kMotmetrics,  ///< py-motmetrics: MT if r >= 0.8, ML if r < 0.2, else PT.
};

struct MotEvalOptions {
  double iou_threshold = 0.5;  ///< CLEAR MOT / IDF1 match threshold on IoU.
  GtFormat gt_format = GtFormat::kAuto;
  /// MOT16/17 only: ground truth below this visibility is ignored (like a distractor).
  double min_visibility = 0.0;
  MtConvention mt_convention = MtConvention::kDevkit;
};

/// "devkit" or "motmetrics".
const char* to_string(MtConvention convention);

/// The category of one trajectory; kNone only under kDevkit (see MtConvention).
enum class TrackCoverage : std::uint8_t { kMostlyTracked, kPartiallyTracked, kMostlyLost, kNone };

/// Classifies a trajectory with `gt_frames` (> 0) evaluated ground-truth rows of
/// which `tracked_frames` are matched; `last_result_frame` is F of kDevkit (the
/// last frame with a result box not after the ground truth's last frame; 0 when
/// there is none).
TrackCoverage classify_track(int tracked_frames, int gt_frames, int last_result_frame,
                             MtConvention convention);

/// Additive counts of one or more sequences (sum two with operator+=).
struct MotCounts {
  int num_frames = 0;
  int num_objects = 0;         ///< Ground-truth entries (the GT of MOTA's denominator).
  int num_predictions = 0;     ///< Hypothesis entries.
  int num_unique_objects = 0;  ///< Distinct ground-truth ids ("GT" column).
  int num_matches = 0;         ///< Matched pairs, switches included (TP).
  int num_switches = 0;        ///< IDSW.
  int num_false_positives = 0;
  int num_misses = 0;          ///< FN.
  int num_fragmentations = 0;  ///< Frag: tracked -> untracked transitions inside a track's span.
  int mostly_tracked = 0;      ///< MT, by the MtConvention used (classify_track).
  int partially_tracked = 0;   ///< PT.
  int mostly_lost = 0;         ///< ML: tracked < 20 % of its frames.
  double sum_distance = 0.0;   ///< Sum of (1 - IoU) over matches.
  int idtp = 0;
  int idfp = 0;
  int idfn = 0;
  MotCounts& operator+=(const MotCounts& o);
};

/// Ratios derived from MotCounts, all in [0, 1] (MOTA may be negative).
struct MotSummary {
  MotCounts counts;
  double mota = 0.0;
  double motp = 0.0;  ///< Mean 1 - IoU of the matches (py-motmetrics convention).
  double recall = 0.0;
  double precision = 0.0;
  double idf1 = 0.0;
  double idp = 0.0;
  double idr = 0.0;
};

constexpr int kHotaAlphas = 19;  ///< alpha = 0.05 * (k + 1), k = 0..18.

/// The HOTA localisation threshold of index k: 0.05 * (k + 1).
double alpha_value(int k);

/// HOTA of one sequence or of several combined. Scores in [0, 1].
struct HotaResult {
  double hota = 0.0;  ///< Mean over alpha.
  double deta = 0.0;
  double assa = 0.0;
  double loca = 0.0;  ///< Mean IoU of the TP pairs (1 at an alpha without TP).
  std::array<double, kHotaAlphas> hota_alpha{};
  std::array<double, kHotaAlphas> deta_alpha{};  ///< TP / (TP + FN + FP).
  std::array<double, kHotaAlphas> assa_alpha{};
  std::array<double, kHotaAlphas> loca_alpha{};
  std::array<int, kHotaAlphas> tp_alpha{};  ///< Matched pairs at alpha (TrackEval HOTA_TP).
  std::array<int, kHotaAlphas> fn_alpha{};
  std::array<int, kHotaAlphas> fp_alpha{};
};

/// MOT16/17 ground truth preprocessing as the MOTChallenge devkit does: tracker
/// boxes that match (IoU >= 0.5, Hungarian per frame) a distractor (classes 2, 6,
/// 7, 8, 12, or a pedestrian under min_visibility) are removed from `result`;
/// then only pedestrians (class 1) with consider flag != 0 are kept in `gt`.
/// MOT15 input is returned unchanged.
void preprocess_mot16(std::vector<MotRow>& gt, std::vector<MotRow>& result,
                      const MotEvalOptions& options);

/// CLEAR MOT and identity counts of one sequence (no preprocessing).
MotCounts count_mot(const std::vector<MotRow>& gt, const std::vector<MotRow>& result,
                    const MotEvalOptions& options = {});
MotSummary summarize(const MotCounts& counts);
/// HOTA of one sequence (no preprocessing).
HotaResult compute_hota(const std::vector<MotRow>& gt, const std::vector<MotRow>& result);

/// Several sequences' HOTA as TrackEval's combine_sequences: TP, FN, FP summed
/// per alpha; AssA_alpha = sum(AssA_alpha * TP_alpha) / max(1, sum TP_alpha), LocA
/// likewise; DetA and HOTA per alpha from those; then the means over alpha.
/// Not the mean of the sequences' HOTA.
HotaResult combine_hota(const std::vector<HotaResult>& sequences);

struct SequenceReport {
  std::string name;
  MotSummary mot;
  HotaResult hota;
  MtConvention mt_convention = MtConvention::kDevkit;  ///< The one MT/PT/ML used.
};

/// Preprocesses (by options.gt_format) and computes every metric.
SequenceReport evaluate_sequence(const std::string& name, std::vector<MotRow> gt,
                                 std::vector<MotRow> result, const MotEvalOptions& options = {});

/// The "COMBINED" report of several sequences: CLEAR MOT and identity metrics
/// from the summed counts, HOTA by combine_hota. mt_convention is that of the
/// first report (kDevkit when there is none).
SequenceReport combine_reports(const std::vector<SequenceReport>& reports);

/// A fixed-width table, one row per report, plus the COMBINED row
/// (combine_reports) when there are several. Ratios printed as percent with
/// `decimals` digits.
std::string format_table(const std::vector<SequenceReport>& reports, int decimals = 1);

/// IoU of two boxes given as (left, top, width, height); 0 when disjoint.
double box_iou(const MotRow& a, const MotRow& b);

}  // namespace twinsight::metrics
