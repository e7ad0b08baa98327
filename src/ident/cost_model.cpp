#include "twinsight/ident/cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "twinsight/core/angle.hpp"
#include "twinsight/ident/rules.hpp"

namespace twinsight::ident {
namespace {

/// The newest buffer_length_frames slots of the pair's tracklet.
std::size_t buffer_slots(const IdentifierConfig& c) {
  return static_cast<std::size_t>(c.buffer_length_frames);
}

TimeNs ms_to_ns(double ms) { return static_cast<TimeNs>(std::llround(ms * 1e6)); }

}  // namespace

ModeRules improved_rules(const IdentifierConfig& config) {
  ModeRules r;
  r.stream_lag_ns = ms_to_ns(config.stream_lag_ms);
  r.evidence = config.evidence_time_constant_s > 0.0;
  r.evidence_delay_ns = ms_to_ns(config.evidence_delay_ms);
  r.encounter_overlap = config.encounter_overlap > 0.0 ? config.encounter_overlap : 0.0;
  r.ambiguity_margin = config.ambiguity_margin > 0.0 ? config.ambiguity_margin : 0.0;
  r.confirm_frames = config.bind_confirm_frames;
  return r;
}

CostModel::~CostModel() = default;

PairCost PaperCost::cost(const PairContext& pair, std::vector<HeadingPair>& scratch) const {
  PairCost out;
  if (!pair.newest_rad) return out;
  stream_pairs(pair.tracklet, buffer_slots(c_), kAllSlots, pair.headings, pair.robot_id, scratch);
  const double pos_px =
      position_distance_px(pair.memory, pair.position_px, c_.image_diagonal_px);
  out.raw = identification_cost(scratch, pair.gamma, pos_px, c_.image_diagonal_px, c_.tau_frames,
                                false);
  out.g = out.raw;
  out.by_heading = out.raw < kNoEvidenceCost;
  return out;
}

ImprovedCost::HeadingCost ImprovedCost::heading_cost(const PairContext& pair,
                                                     std::vector<HeadingPair>& scratch) const {
  stream_pairs(pair.tracklet, buffer_slots(c_), kAllSlots, pair.headings, pair.robot_id, scratch);
  const double pos_px =
      position_distance_px(pair.memory, pair.position_px, c_.image_diagonal_px);
  const bool weighted = c_.use_heading_confidence;
  HeadingCost h;
  h.g = identification_cost(scratch, pair.gamma, pos_px, c_.image_diagonal_px, c_.tau_frames,
                            weighted);
  h.evidence = h.g < kNoEvidenceCost;
  const bool short_term = h.evidence;  // the buffer holds tau pairs
  const bool short_term_disagrees =
      short_term && judge_heading_pairs(scratch, c_.tau_frames, weighted,
                                        c_.max_mean_heading_error_rad) ==
                        HeadingVerdict::kDisagrees;
  const std::optional<double> long_term =
      pair.evidence != nullptr ? long_term_mean(*pair.evidence, c_.tau_frames) : std::nullopt;
  if (long_term) {
    const bool long_term_disagrees = *long_term > c_.max_mean_heading_error_rad;
    if (evidence_contradicted(short_term, short_term_disagrees, long_term_disagrees)) {
      h.evidence_void = true;  // the buffer decides this frame
    } else {
      // Long-term evidence replaces the buffer mean in the heading term.
      const double w = std::max(pair.gamma, c_.min_heading_weight);
      h.g = blended_cost(w, *long_term, pos_px, c_.image_diagonal_px);
      h.evidence = true;
      if (long_term_disagrees) h.g = kNoEvidenceCost;
    }
  }
  if (short_term_disagrees) h.g = kNoEvidenceCost;  // evidence disagrees: never this pair
  return h;
}

bool ImprovedCost::stale_disagrees(const PairContext& pair,
                                   std::vector<HeadingPair>& scratch) const {
  if (!pair.memory.has_broadcast || c_.stale_heading_gate_rad >= kPi) return false;
  last_broadcast_pairs(pair.tracklet, buffer_slots(c_), kAllSlots, pair.memory, scratch);
  return judge_heading_pairs(scratch, c_.tau_frames, c_.use_heading_confidence,
                             c_.stale_heading_gate_rad) == HeadingVerdict::kDisagrees;
}

PairCost ImprovedCost::cost(const PairContext& pair, std::vector<HeadingPair>& scratch) const {
  const bool bound = pair.memory.tracklet_id == pair.tracklet.id;
  PairCost out;
  HeadingCost h;
  if (pair.newest_rad) h = heading_cost(pair, scratch);
  out.evidence_void = h.evidence_void;
  double g = h.g;
  if (!h.evidence && (pair.newest_rad || !stale_disagrees(pair, scratch))) {
    // Position continuity: hold the current tracklet, or take an unlabelled one near
    // the remembered robot's predicted ground position.
    const std::optional<double> held =
        continuity_cost(pair.memory, bound, pair.ground_m, pair.stamp, c_);
    if (held) g = *held;
  }
  if (!bound && g < kNoEvidenceCost &&
      !reachable_from_memory(pair.memory, pair.ground_m, pair.stamp, c_)) {
    out.refusal = PairRefusal::kUnreachable;
    g = kNoEvidenceCost;
  }
  if (g < kNoEvidenceCost && refused_as_opponent(pair.tracklet)) {
    out.refusal = PairRefusal::kOpponent;  // the other team's colour: never a teammate's label
    g = kNoEvidenceCost;
  }
  out.raw = g;
  out.by_heading = h.evidence && g < kNoEvidenceCost;
  out.g = bound && g < kNoEvidenceCost ? with_bound_bonus(g, c_.bound_bonus) : g;
  return out;
}

std::shared_ptr<const CostModel> make_cost_model(const IdentifierConfig& config) {
  if (config.mode == CostMode::kPaper) return std::make_shared<const PaperCost>(config);
  return std::make_shared<const ImprovedCost>(config);
}

}  // namespace twinsight::ident
