// The cost model of a mode (IdentifierConfig::mode): how one (tracklet, robot) pair's
// G is made, chosen once when the Identifier is built (make_cost_model()), and the
// rules around G the mode turns on (ModeRules). PaperCost is the paper's G exactly;
// ImprovedCost adds the rules of docs/identification.md ("Modes").
//
// Models are immutable and pure (thread-compatible): the only outputs are the returned
// PairCost and the scratch vector.
#pragma once
#include <cstdint>
#include <memory>
#include <opencv2/core/types.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/ident/cost.hpp"
#include "twinsight/ident/heading_lookup.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/ident/state.hpp"
#include "twinsight/track/tracklet.hpp"

namespace twinsight::ident {

/// The frame-level rules a mode turns on, resolved once from the config (all off in
/// paper mode, the default ModeRules).
struct ModeRules {
  TimeNs stream_lag_ns = 0;        ///< stream_lag_ms, ns (0: the paper's rule).
  bool evidence = false;           ///< Long-term evidence (evidence_time_constant_s > 0).
  TimeNs evidence_delay_ns = 0;    ///< evidence_delay_ms, ns.
  double encounter_overlap = 0.0;  ///< Encounters (0: off).
  double ambiguity_margin = 0.0;   ///< The ambiguity rule (0: off).
  int confirm_frames = 1;          ///< The confirmation of new bindings (1: off).
};

/// The rules the improved mode turns on with `config`'s values (config.mode is not read).
ModeRules improved_rules(const IdentifierConfig& config);

/// Everything one (tracklet, robot) pair's G depends on; references into the frame.
struct PairContext {
  const track::Tracklet& tracklet;
  int robot_id;
  const RobotMemory& memory;
  const std::optional<double>& newest_rad;     ///< R_rot[1] when the stream is fresh.
  const Evidence* evidence;                    ///< Long-term evidence; nullptr when off.
  const std::optional<cv::Point2d>& ground_m;  ///< The tracklet's newest ground point.
  cv::Point2f position_px;                     ///< T_pos[1].
  const HeadingLookup& headings;
  double gamma;  ///< This frame's gamma.
  TimeNs stamp;  ///< This frame's stamp.
};

/// A gate that refused a pair which G would have allowed.
enum class PairRefusal : std::uint8_t {
  kNone,
  kUnreachable,  ///< The reachability gate.
  kOpponent,     ///< The tracklet wears the other team's marker.
};

struct PairCost {
  double raw = kNoEvidenceCost;  ///< G before the bound bonus.
  double g = kNoEvidenceCost;    ///< G the assignment solves (after the bound bonus).
  bool by_heading = false;       ///< Heading evidence made raw (< kNoEvidenceCost).
  bool evidence_void = false;    ///< The buffer contradicts the long-term evidence: void it.
  PairRefusal refusal = PairRefusal::kNone;
};

class CostModel {
 public:
  explicit CostModel(ModeRules rules) : rules_(rules) {}
  virtual ~CostModel();
  /// The frame-level rules of this model's mode.
  [[nodiscard]] const ModeRules& rules() const { return rules_; }
  /// G of `pair`; `scratch` is working space (its contents are unspecified afterwards).
  [[nodiscard]] virtual PairCost cost(const PairContext& pair,
                                      std::vector<HeadingPair>& scratch) const = 0;

 private:
  ModeRules rules_;
};

/// The paper's G: identification_cost() with the plain mean while the robot's stream is
/// fresh, kNoEvidenceCost otherwise; no bonus, no gate.
class PaperCost final : public CostModel {
 public:
  explicit PaperCost(IdentifierConfig config) : CostModel(ModeRules{}), c_(std::move(config)) {}
  [[nodiscard]] PairCost cost(const PairContext& pair,
                              std::vector<HeadingPair>& scratch) const override;

 private:
  IdentifierConfig c_;
};

/// The improved G: the paper's G with confidence weights, then the heading gate, the
/// long-term evidence, the stale heading gate, hold and position continuity, the
/// reachability gate, the opponent refusal and the bound bonus, in this order.
class ImprovedCost final : public CostModel {
 public:
  explicit ImprovedCost(IdentifierConfig config)
      : CostModel(improved_rules(config)), c_(std::move(config)) {}
  [[nodiscard]] PairCost cost(const PairContext& pair,
                              std::vector<HeadingPair>& scratch) const override;

 private:
  /// G from heading evidence while the stream is fresh (buffer mean, or long-term mean).
  struct HeadingCost {
    double g = kNoEvidenceCost;
    bool evidence = false;  ///< Heading evidence decided g (the gates included).
    bool evidence_void = false;
  };
  [[nodiscard]] HeadingCost heading_cost(const PairContext& pair,
                                         std::vector<HeadingPair>& scratch) const;
  /// The stale heading gate: without a fresh stream, the buffer's seen headings disagree
  /// with the robot's last broadcast heading.
  [[nodiscard]] bool stale_disagrees(const PairContext& pair,
                                     std::vector<HeadingPair>& scratch) const;

  IdentifierConfig c_;
};

/// The cost model of `config.mode`.
std::shared_ptr<const CostModel> make_cost_model(const IdentifierConfig& config);

}  // namespace twinsight::ident
