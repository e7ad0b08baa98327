#include <cmath>
#include <string>

#include "twinsight/core/angle.hpp"
#include "twinsight/ident/identifier.hpp"

namespace twinsight::ident {

const char* to_string(IdState s) {
  switch (s) {
    case IdState::kIdentified:
      return "identified";
    case IdState::kPositionOnly:
      return "position_only";
    case IdState::kPredicted:
      return "predicted";
    case IdState::kLost:
      return "lost";
  }
  return "unknown";
}

IdentifierConfig parse_identifier_config(const config::Map& m) {
  IdentifierConfig c;
  std::string mode = c.mode == CostMode::kPaper ? "paper" : "improved";
  m.read_choice("mode", mode, {"paper", "improved"});
  c.mode = mode == "paper" ? CostMode::kPaper : CostMode::kImproved;
  m.read("tau_frames", c.tau_frames, 1, 1000);
  m.read("buffer_length_frames", c.buffer_length_frames, 1, 1000);
  m.read("image_diagonal_px", c.image_diagonal_px, 1.0, 100000.0);
  m.read("include_tentative", c.include_tentative);
  std::vector<double> ids;
  m.read("robot_ids", ids, 0, 0.0, 65535.0);
  c.robot_ids.clear();
  for (const double id : ids) {
    if (std::floor(id) != id) m.fail("robot_ids", "a sequence of integers in [0, 65535]");
    c.robot_ids.push_back(static_cast<int>(id));
  }
  m.read("use_heading_confidence", c.use_heading_confidence);
  m.read("bound_bonus", c.bound_bonus, 0.0, 1.0);
  m.read("max_mean_heading_error_rad", c.max_mean_heading_error_rad, 0.0, kPi);
  m.read("hold_cost", c.hold_cost, 0.0, 1.4);
  m.read("rebind_max_distance_m", c.rebind_max_distance_m, 0.0, 100.0);
  m.read("evidence_time_constant_s", c.evidence_time_constant_s, 0.0, 3600.0);
  m.read("evidence_delay_ms", c.evidence_delay_ms, 0.0, 10000.0);
  m.read("heading_error_cap_rad", c.heading_error_cap_rad, 0.0, kPi);
  m.read("bind_confirm_frames", c.bind_confirm_frames, 1, 1000);
  m.read("ambiguity_margin", c.ambiguity_margin, 0.0, 10.0);
  m.read("min_heading_weight", c.min_heading_weight, 0.0, 1.0);
  m.read("stale_heading_gate_rad", c.stale_heading_gate_rad, 0.0, kPi);
  m.read("encounter_overlap", c.encounter_overlap, 0.0, 1.0);
  m.read("stream_lag_ms", c.stream_lag_ms, 0.0, 10000.0);
  m.read("max_robot_speed_mps", c.max_robot_speed_mps, 0.0, 20.0);
  m.read("reach_margin_m", c.reach_margin_m, 0.0, 100.0);
  m.read("reach_margin_fraction", c.reach_margin_fraction, 0.0, 10.0);
  m.read("label_memory_s", c.label_memory_s, 0.0, 3600.0);
  m.read("max_prediction_s", c.max_prediction_s, 0.0, 60.0);
  m.read("position_time_constant_s", c.position_time_constant_s, 0.0, 100.0);
  m.read("velocity_time_constant_s", c.velocity_time_constant_s, 0.0, 100.0);
  m.read("filter_reset_distance_m", c.filter_reset_distance_m, 0.0, 1000.0);
  if (c.tau_frames > c.buffer_length_frames) {
    m.fail("tau_frames",
           "at most buffer_length_frames (" + std::to_string(c.buffer_length_frames) + ")");
  }
  m.finish();
  return c;
}

}  // namespace twinsight::ident
