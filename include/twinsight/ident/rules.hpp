// The rules of identification (docs/identification.md lists each with its test), as
// pure functions of their arguments: which slots give heading pairs, the stream lag,
// the heading verdicts (heading gate, stale heading gate, encounter confirmation), the
// long-term evidence, position continuity, the reachability gate, the opponent
// refusal, the encounter overlap, the ambiguity margin, the assignment and the
// confidences. The Identifier applies them in order; CostModel combines those of G.
//
// Pure and deterministic (thread-compatible); the only state they touch is the one
// passed by reference (RobotMemory, Evidence).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <opencv2/core/types.hpp>
#include <optional>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/ident/cost.hpp"
#include "twinsight/ident/heading_lookup.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/ident/state.hpp"
#include "twinsight/track/tracklet.hpp"

namespace twinsight::ident {

// ---- tracklet slots --------------------------------------------------------------

/// T_rot[k] is valid: a detection with a heading whose absolute heading is defined
/// (the bearing needs a ground point that is not above the horizon).
bool has_seen_heading(const track::TrackletSample& s);
/// The slot's ground point is valid (a detection with ground_status kValid).
bool has_ground(const track::TrackletSample& s);
/// T_pos[1]: the newest slot's filtered centre (the tracklet's centre if no history).
cv::Point2f newest_position_px(const track::Tracklet& t);
/// The newest valid ground point of the tracklet within its history, if any.
std::optional<cv::Point2d> newest_ground_m(const track::Tracklet& t);
/// The rows of G: the tracklets in state kConfirmed or kLost (and kTentative when
/// `include_tentative`), in input order; pointers into `tracklets`.
std::vector<const track::Tracklet*> usable_rows(const std::vector<track::Tracklet>& tracklets,
                                                bool include_tentative);

// ---- heading pairs ---------------------------------------------------------------

/// No lower stamp bound for collect_heading_pairs().
constexpr TimeNs kAllSlots = std::numeric_limits<TimeNs>::min();

/// Fills `out` (cleared first) with the pairs (T_rot[k], broadcast_at(stamp of slot k)) of
/// the newest `max_slots` slots of `t`, newest first, stopping at the first slot not newer
/// than `after_ns`; a slot counts when has_seen_heading() and broadcast_at (a callable
/// TimeNs -> std::optional<double>, rad) knows the broadcast heading.
template <class BroadcastAt>
void collect_heading_pairs(const track::Tracklet& t, std::size_t max_slots, TimeNs after_ns,
                           BroadcastAt&& broadcast_at, std::vector<HeadingPair>& out) {
  out.clear();
  const std::size_t slots = std::min(t.history.size(), max_slots);
  for (std::size_t k = 0; k < slots; ++k) {
    const track::TrackletSample& s = t.history[k];
    if (s.stamp_ns <= after_ns) break;
    if (!has_seen_heading(s)) continue;
    const std::optional<double> b = broadcast_at(s.stamp_ns);
    if (b) out.push_back({s.obs.abs_heading_rad, *b, s.obs.heading_confidence});
  }
}

/// collect_heading_pairs() against robot `robot_id`'s stream in `headings` (R_rot[k]).
void stream_pairs(const track::Tracklet& t, std::size_t max_slots, TimeNs after_ns,
                  const HeadingLookup& headings, int robot_id, std::vector<HeadingPair>& out);
/// collect_heading_pairs() against the robot's last broadcast heading (none without one).
void last_broadcast_pairs(const track::Tracklet& t, std::size_t max_slots, TimeNs after_ns,
                          const RobotMemory& memory, std::vector<HeadingPair>& out);

// ---- stream lag ------------------------------------------------------------------

/// Step of the probe for a stream's newest covered heading (stream_lag_ms).
constexpr TimeNs kLagStepNs = 20'000'000;

/// R_rot[1] of robot `robot_id` at `stamp` when its stream is fresh (not stale and
/// covering the stamp); a fresh stream that does not cover it yet stands in with its
/// heading up to `max_lag_ns` earlier, probed in kLagStepNs steps (0: the paper's rule).
std::optional<double> fresh_heading(const HeadingLookup& headings, int robot_id, TimeNs stamp,
                                    TimeNs max_lag_ns);

// ---- heading verdicts ------------------------------------------------------------

enum class HeadingVerdict : std::uint8_t {
  kNone,       ///< No verdict: fewer than tau pairs (or an undefined mean).
  kAgrees,     ///< Mean error <= the gate.
  kDisagrees,  ///< Mean error > the gate.
};

/// The verdict of `pairs` against a gate, rad (heading gate max_mean_heading_error_rad,
/// stale heading gate, encounter confirmation): kNone below `tau_frames` pairs, else
/// mean_heading_error(pairs, weighted) against `gate_rad`.
HeadingVerdict judge_heading_pairs(const std::vector<HeadingPair>& pairs, int tau_frames,
                                   bool weighted, double gate_rad);

// ---- long-term evidence ----------------------------------------------------------

/// How slots enter Evidence (evidence_time_constant_s and its companions).
struct EvidenceParams {
  double time_constant_s = 0.0;  ///< Decay time constant, s (> 0).
  double error_cap_rad = 0.0;    ///< Per-pair error cap, rad.
  bool weighted = true;          ///< Weight max(heading_confidence, 0.05), else 1.
};

/// Adds to `e`, oldest first, every slot of `t` newer than e.consumed_ns and not newer
/// than `final_ns` (its broadcast has arrived): its capped error against robot
/// `robot_id`'s stream enters the decayed sums (decay exp(-dt / time constant)).
void accumulate_evidence(Evidence& e, const track::Tracklet& t, const HeadingLookup& headings,
                         int robot_id, TimeNs final_ns, const EvidenceParams& params);
/// The long-term mean error, rad, once `e` holds `tau_frames` (decayed) pairs.
std::optional<double> long_term_mean(const Evidence& e, int tau_frames);
/// The evidence is void when the buffer's verdict contradicts it (a tracker swap):
/// true when `short_term` (the buffer holds tau pairs) and the two gates disagree.
bool evidence_contradicted(bool short_term, bool short_term_disagrees,
                           bool long_term_disagrees);
/// Empties `e` but keeps e.consumed_ns (those slots are not counted again).
void void_evidence(Evidence& e);

// ---- robot memory ----------------------------------------------------------------

/// Gain of a first-order low-pass over dt_s: 1 - exp(-dt / time constant); 1 when the
/// time constant is <= 0 (no filtering), 0 when dt_s <= 0.
double low_pass_gain(double dt_s, double time_constant_s);
/// The robot was seen within `label_memory_s` of `stamp`.
bool remembered(const RobotMemory& m, TimeNs stamp, double label_memory_s);
/// Filtered ground position + velocity x min(time since the filter update, max_prediction_s).
cv::Point2d predict_ground(const RobotMemory& m, TimeNs stamp, double max_prediction_s);
/// One ground measurement `meas_m` at `stamp` into the low-pass filter of `m`
/// (position_time_constant_s, velocity_time_constant_s); the first one, or one farther
/// than filter_reset_distance_m from the prediction, resets it (velocity 0).
void filter_ground(RobotMemory& m, const cv::Point2d& meas_m, TimeNs stamp,
                   const IdentifierConfig& c);
/// Distance ||T_pos[1] - R_pos[1]||, px; `c_max_px` for a robot never assigned.
double position_distance_px(const RobotMemory& m, const cv::Point2f& position_px,
                            double c_max_px);

// ---- position continuity ---------------------------------------------------------

/// G without heading evidence (improved): hold_cost for the robot's current tracklet
/// (`bound`), hold_cost + 0.5 d / rebind_max_distance_m for another tracklet whose ground
/// point `ground_m` is d <= rebind_max_distance_m from the remembered robot's predicted
/// position; std::nullopt when neither holds (G stays as it was).
std::optional<double> continuity_cost(const RobotMemory& m, bool bound,
                                      const std::optional<cv::Point2d>& ground_m, TimeNs stamp,
                                      const IdentifierConfig& c);

// ---- gates -----------------------------------------------------------------------

/// The reachability gate of IdentifierConfig::max_robot_speed_mps: can a robot last
/// predicted at `predicted_m` (observer frame) be at `seen_m` after `unseen_s` seconds?
/// True when the distance is at most speed x unseen_s + margin_m + margin_fraction x
/// |seen_m|; always true when `max_speed_mps` <= 0 (gate off).
bool reachable(const cv::Point2d& predicted_m, const cv::Point2d& seen_m, double unseen_s,
               double max_speed_mps, double margin_m, double margin_fraction);
/// reachable() for robot memory `m` and a tracklet's ground point `seen_m`: true when the
/// gate is off, the robot has no remembered position, was forgotten (unseen longer than
/// label_memory_s) or none is seen.
bool reachable_from_memory(const RobotMemory& m, const std::optional<cv::Point2d>& seen_m,
                           TimeNs stamp, const IdentifierConfig& c);
/// The opponent refusal: a tracklet wearing the other team's marker never carries a
/// teammate's label.
bool refused_as_opponent(const track::Tracklet& t);
/// The hysteresis: G of a robot's current tracklet lowered by `bonus` (not below 0).
double with_bound_bonus(double g, double bonus);

// ---- encounters ------------------------------------------------------------------

/// Two boxes meet when their intersection exceeds `overlap` x the smaller box's area
/// (a box of area 0 meets none).
bool boxes_meet(const cv::Rect2f& a, const cv::Rect2f& b, double overlap);
/// After an encounter at `since_ns`: the binding of `t` to robot `robot_id` is confirmed
/// when tau pairs seen after it agree (max_mean_heading_error_rad against the stream when
/// `fresh`, else stale_heading_gate_rad against the last broadcast heading).
bool encounter_confirmed(const track::Tracklet& t, TimeNs since_ns, int robot_id, bool fresh,
                         const RobotMemory& m, const HeadingLookup& headings,
                         const IdentifierConfig& c);

// ---- assignment ------------------------------------------------------------------

/// The Hungarian assignment on `cost` (rows tracklets, columns robots): the row of each
/// column, -1 where none or where the assigned G >= kNoEvidenceCost (no label).
std::vector<int> assign_rows(const Eigen::MatrixXd& cost);
/// The ambiguity rule of IdentifierConfig::ambiguity_margin on the cost matrix `g`
/// (rows tracklets, columns robots): true when g(i, j) + margin <= g(i, k) for every other
/// column k and <= g(l, j) for every other row l. Always true for margin <= 0.
bool unambiguous(const Eigen::MatrixXd& g, int i, int j, double margin);
/// 1 for every row some column of `row_of_column` (-1 none) holds, `rows` entries.
std::vector<std::uint8_t> taken_rows(const std::vector<int>& row_of_column, std::size_t rows);
/// The row of tracklet `tracklet_id` when no robot took it and it may be column `j`'s
/// (g < kNoEvidenceCost); marks it taken. -1 otherwise.
int keep_current_if_free(const std::vector<const track::Tracklet*>& rows, int tracklet_id, int j,
                         const Eigen::MatrixXd& g, std::vector<std::uint8_t>& row_taken);
/// The ambiguity rule on the new heading bindings of `row_of_column` (the row per robot
/// column, -1 none; `current_tracklet` the tracklet each robot holds, `by_heading` row-major
/// per (row, column)): a refused robot keeps its current tracklet when no other robot took
/// it, else gets none. Returns the number of refusals.
int refuse_ambiguous(const std::vector<const track::Tracklet*>& rows,
                     const std::vector<int>& current_tracklet, const Eigen::MatrixXd& raw,
                     const std::vector<std::uint8_t>& by_heading, double margin,
                     std::vector<int>& row_of_column);

// ---- confidences -----------------------------------------------------------------

/// Confidence of a binding with G `raw_g` (before the bonus): 1 - G when heading evidence
/// decided it, 0.5 (2 - G) when held or re-bound by position; clamped to [0, 1].
double binding_confidence(double raw_g, bool by_heading);
/// The confidence of a robot unseen `unseen_s`: decays linearly to 0 over label_memory_s.
double predicted_confidence(double confidence, double unseen_s, double label_memory_s);

}  // namespace twinsight::ident
