// Identification of visually tracked robots by heading matching
// (Farazi & Behnke 2016; docs/identification.md).
//
// Each frame the Identifier builds the cost matrix G (rows: tracklets, columns:
// configured robots) from the tracklets' seen absolute headings T_rot and
// pixel positions T_pos and the robots' broadcast headings R_rot (sampled at
// the frame stamps of the same buffer slots) and last assigned pixel position
// R_pos, solves it with the Hungarian method (track::solve_assignment) and
// keeps per-robot memory (label, filtered ground position and velocity) so
// that labels survive occlusions longer than a tracklet lives and broadcast
// outages (position continuity).
//
// The paper's formula is available exactly (mode: paper); the default mode
// (improved) adds confidence weights, hysteresis, a heading-agreement gate and
// position continuity on top (see IdentifierConfig). The mode picks the cost model
// (cost_model.hpp) once at construction; each rule is a pure function (rules.hpp)
// and the state kept between frames has its own types (state.hpp).
//
// Threading: Identifier is owned by the pipeline thread (thread-compatible);
// everything here is pure and deterministic (no clocks, no randomness).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <opencv2/core/types.hpp>
#include <utility>
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/angle.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/ident/cost.hpp"
#include "twinsight/ident/heading_lookup.hpp"
#include "twinsight/ident/state.hpp"
#include "twinsight/track/tracklet.hpp"

namespace twinsight::ident {

enum class CostMode : std::uint8_t {
  kPaper,     ///< The paper's G exactly; stale robots get no column, no memory bonus.
  kImproved,  ///< Default: paper's G plus the improvements listed in IdentifierConfig.
};

/// Config key `identifier:` (all keys optional). Defaults are the improved mode.
struct IdentifierConfig {
  CostMode mode = CostMode::kImproved;  ///< `mode`: paper | improved.
  int tau_frames = 5;                   ///< `tau_frames`: min valid heading pairs D_i (tau).
  int buffer_length_frames = 10;  ///< `buffer_length_frames`: newest slots used (<= tracklet's).
  double image_diagonal_px = 1468.6;  ///< `image_diagonal_px`: C_max (1280x720 default).
  bool include_tentative = false;     ///< `include_tentative`: also label tentative tracklets.
  /// `robot_ids`: the configured team. When set, exactly these robots are
  /// identified and reported (a robot never heard from is kLost); ids the lookup
  /// lists outside it are ignored and counted. Empty: HeadingLookup::robots().
  std::vector<int> robot_ids{1, 2, 3};

  // ---- improvements (ignored in paper mode) ----
  /// `use_heading_confidence`: weight slot k by its heading_confidence in the
  /// heading term (sum w d / sum w instead of 1/D sum d).
  bool use_heading_confidence = true;
  /// `bound_bonus`: subtracted from G for a robot's current tracklet (hysteresis).
  double bound_bonus = 0.05;
  /// `max_mean_heading_error_rad`: a pair whose (weighted) mean heading error
  /// exceeds this gets kNoEvidenceCost (evidence disagrees; pi disables).
  double max_mean_heading_error_rad = 0.6;
  /// `hold_cost`: G of a robot and its current tracklet when heading evidence is
  /// missing (stale stream or D_i < tau): the label is held unless evidence disagrees.
  double hold_cost = 1.0;
  /// `rebind_max_distance_m`: without heading evidence, an unlabelled tracklet whose
  /// ground point is this close to a remembered robot's predicted position takes
  /// its label (position continuity), at cost hold_cost + 0.5 * d / this.
  double rebind_max_distance_m = 1.0;
  /// `evidence_time_constant_s`: long-term heading evidence per (tracklet, robot): every
  /// buffer slot older than evidence_delay_ms is compared once with the robot's stream and
  /// the (weighted, capped) error enters an exponentially decaying mean with this time
  /// constant over the tracklet's whole life; G uses it instead of the buffer mean once it
  /// holds tau pairs. 0 disables: buffer mean only, as the paper.
  double evidence_time_constant_s = 3.0;
  /// `evidence_delay_ms`: slots this old are final (their broadcast has arrived).
  double evidence_delay_ms = 250.0;
  /// `heading_error_cap_rad`: per-pair error cap of the long-term mean (a front/back
  /// confusion of the estimator costs at most this); pi disables.
  double heading_error_cap_rad = 1.6;
  /// `bind_confirm_frames`: a robot takes a different tracklet only after the assignment
  /// chose that tracklet this many frames in a row (meanwhile it keeps its current tracklet
  /// if free, else carries no label); 1 = at once.
  int bind_confirm_frames = 3;
  /// `min_heading_weight`: the heading term's weight in G is max(gamma, this) when the pair
  /// has long-term evidence (tau pairs or more), so that much evidence can overturn the
  /// position term, which otherwise keeps a wrong label on its tracklet; 0: gamma (paper).
  double min_heading_weight = 0.0;
  /// `stale_heading_gate_rad`: without a fresh stream (outage), holding or position re-binding
  /// a tracklet is refused when its buffer's seen headings (tau or more) differ on average by
  /// more than this from the robot's last broadcast heading (a tracker swap in the outage);
  /// pi disables.
  double stale_heading_gate_rad = 1.0;
  /// `encounter_overlap`: two usable tracklets whose boxes overlap by more than this share
  /// of the smaller box meet (a crossing, where the tracker may swap them). Afterwards each
  /// keeps its binding but its label is withheld (the robot is reported kPredicted) until
  /// tau heading pairs seen after the encounter agree with the bound robot (mean error <=
  /// max_mean_heading_error_rad, or stale_heading_gate_rad against the last broadcast
  /// heading while the stream is stale). 0 disables.
  double encounter_overlap = 0.3;
  /// `stream_lag_ms`: a fresh (not stale) stream that does not cover the frame stamp yet
  /// (network latency beyond the store's extrapolation) counts as fresh with its heading
  /// up to this much earlier (gamma, R_rot[1]); 0: the paper's rule.
  double stream_lag_ms = 300.0;
  /// `max_robot_speed_mps`: reachability gate. A robot remembered at a ground position
  /// cannot be a tracklet farther from its predicted position than it could have walked
  /// since it was last seen (this speed x unseen time, plus reach_margin_m and
  /// reach_margin_fraction x the tracklet's range for the ground error): such a pair is
  /// never labelled (an opponent elsewhere that happens to face the same way). Positions
  /// are in the observer frame, so a moving observer needs its ego-motion in this speed.
  /// 0 disables.
  double max_robot_speed_mps = 0.6;
  /// `ambiguity_margin`: a new binding by heading evidence is made only when its G (before
  /// the bound bonus) is lower by at least this than G of the same tracklet with every
  /// other robot and of the same robot with every other tracklet (two teammates facing
  /// alike, a robot out of view whose stream fits as well): meanwhile the robot keeps its
  /// current tracklet if free, else carries no label. 0 disables.
  double ambiguity_margin = 0.0;
  /// `reach_margin_m`: the gate's constant slack, m.
  double reach_margin_m = 0.5;
  /// `reach_margin_fraction`: the gate's slack per metre of the tracklet's range.
  double reach_margin_fraction = 0.15;

  // ---- memory and smoothing (both modes) ----
  /// `label_memory_s`: a robot unseen this long becomes kLost (no prediction, no rebind).
  double label_memory_s = 10.0;
  /// `max_prediction_s`: prediction of unseen robots uses velocity for at most this long.
  double max_prediction_s = 1.0;
  /// `position_time_constant_s`: first-order low-pass of ground positions (0 = none).
  double position_time_constant_s = 0.2;
  /// `velocity_time_constant_s`: low-pass of the velocity from filtered positions.
  double velocity_time_constant_s = 0.5;
  /// `filter_reset_distance_m`: a measurement this far from the prediction resets the filter.
  double filter_reset_distance_m = 1.5;
};

/// Reads the `identifier:` mapping `m` (range-checked) and calls m.finish().
/// Throws config::ConfigError naming file, key and value.
IdentifierConfig parse_identifier_config(const config::Map& m);
/// The `identifier:` section's keys.
const config::Section<IdentifierConfig>& identifier_config_schema();

struct RobotEstimate {
  int robot_id = -1;
  IdState state = IdState::kLost;
  int tracklet_id = -1;      ///< Bound tracklet, -1 none.
  cv::Point2d ground_xy_m;   ///< Low-pass filtered (predicted when not seen), observer frame.
  cv::Point2d velocity_m_s;  ///< Low-pass filtered ground velocity.
  double heading_rad = 0.0;  ///< Broadcast heading when fresh, else the seen one, else last.
  double confidence = 0.0;   ///< [0, 1]: 1 - G for heading evidence; lower otherwise.
  TimeNs last_seen_ns = 0;   ///< Stamp of the last frame with a bound detection (0 never).
};

class CostModel;  // cost_model.hpp

/// Failure and event counters (monotonic since construction).
struct IdentifierStats {
  std::uint64_t updates = 0;
  std::uint64_t label_changes = 0;      ///< A robot bound to a different tracklet than before.
  std::uint64_t heading_bindings = 0;   ///< New bindings decided by heading evidence.
  std::uint64_t position_rebinds = 0;   ///< New bindings by position continuity.
  std::uint64_t lost_events = 0;        ///< Robots turning kLost.
  std::uint64_t ignored_robot_ids = 0;  ///< Lookup ids outside robot_ids (per id per update).
  std::uint64_t unreachable_pairs = 0;  ///< Pairs refused by the reachability gate.
  std::uint64_t ambiguous_bindings = 0; ///< New heading bindings refused as ambiguous.
  std::uint64_t opponent_pairs = 0;     ///< Pairs refused: the tracklet wears the other
                                        ///< team's marker (Tracklet::team, improved mode).
};

class Identifier {
 public:
  explicit Identifier(IdentifierConfig config = {});

  /// One frame: labels `tracklets` (kConfirmed and kLost; kTentative when
  /// configured) at frame stamp `stamp`. Returns one estimate per robot, sorted
  /// by robot id; the reference stays valid until the next update().
  const std::vector<RobotEstimate>& update(const std::vector<track::Tracklet>& tracklets,
                                           const HeadingLookup& headings, TimeNs stamp);

  [[nodiscard]] const std::vector<RobotEstimate>& estimates() const { return estimates_; }
  /// Robot id labelling `tracklet_id` after the last update, -1 none.
  [[nodiscard]] int robot_for_tracklet(int tracklet_id) const;
  /// Last G after the bonus (rows: the usable tracklets in input order, cols: robots by id).
  [[nodiscard]] const Eigen::MatrixXd& last_cost() const { return cost_; }
  [[nodiscard]] const IdentifierStats& stats() const { return stats_; }
  [[nodiscard]] const IdentifierConfig& config() const { return config_; }

 private:
  /// G of one frame before the bound bonus, and which pairs heading evidence decided.
  struct CostTable {
    Eigen::MatrixXd raw;                  ///< Rows: usable tracklets; cols: robots.
    std::vector<std::uint8_t> by_heading;  ///< Row-major, one per (row, column).
    [[nodiscard]] bool heading_decided(int i, int j) const {
      return by_heading[static_cast<std::size_t>(i) * static_cast<std::size_t>(raw.cols()) +
                        static_cast<std::size_t>(j)] != 0;
    }
  };

  /// The robots (columns), sorted by id: the configured team when set (lookup ids
  /// outside it are ignored and counted), else whatever the lookup lists.
  [[nodiscard]] std::vector<int> team(const HeadingLookup& headings);
  /// Forgets the encounters and the evidence of tracklets not in `tracklets`; records
  /// this frame's encounters among `rows`.
  void note_tracklets(const std::vector<track::Tracklet>& tracklets,
                      const std::vector<const track::Tracklet*>& rows, TimeNs stamp);
  /// Fills cost_ (after the bonus) and returns G before it.
  CostTable score(const std::vector<const track::Tracklet*>& rows, const std::vector<int>& robots,
                  const std::vector<std::optional<double>>& newest, double gamma,
                  const HeadingLookup& headings, TimeNs stamp);
  /// The confirmation rule on the new bindings of `row_of_column` (BindingGuard).
  void confirm_bindings(const std::vector<const track::Tracklet*>& rows,
                        const std::vector<int>& robots, const std::vector<int>& current,
                        std::vector<int>& row_of_column);
  /// Robot `robot_id` (memory `mem`) bound to tracklet `t` this frame at G `raw_g` (before
  /// the bonus): memory, counters and robot_of_tracklet_. Returns true when its label is
  /// withheld (an encounter not yet confirmed).
  bool bind(RobotMemory& mem, int robot_id, const track::Tracklet& t, double raw_g,
            bool by_heading, const std::optional<double>& newest, const HeadingLookup& headings,
            TimeNs stamp);
  /// Robot memory `mem` with no tracklet this frame.
  void release(RobotMemory& mem, const std::optional<double>& newest, TimeNs stamp) const;
  [[nodiscard]] RobotEstimate estimate_of(const RobotMemory& mem, int robot_id, bool withheld,
                                          TimeNs stamp) const;

  IdentifierConfig config_;
  std::shared_ptr<const CostModel> model_;  ///< The mode's cost model and rules (immutable).
  std::map<int, RobotMemory> memory_;
  std::map<std::pair<int, int>, Evidence> evidence_;  ///< (tracklet id, robot id).
  BindingGuard guard_;
  EncounterLog encounters_;

  std::vector<RobotEstimate> estimates_;
  std::map<int, int> robot_of_tracklet_;
  Eigen::MatrixXd cost_;
  IdentifierStats stats_;
};

}  // namespace twinsight::ident
