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

namespace {

const config::Choices<CostMode> kCostModes = {{"paper", CostMode::kPaper},
                                              {"improved", CostMode::kImproved}};

/// robot_ids: a sequence of integer ids.
void read_robot_ids(const config::Map& m, IdentifierConfig& c) {
  if (!m.has("robot_ids")) {
    std::vector<double> unused;
    m.read("robot_ids", unused, 0, 0.0, 65535.0);  // marks a null value read
    return;
  }
  std::vector<double> ids;
  m.read("robot_ids", ids, 0, 0.0, 65535.0);
  c.robot_ids.clear();
  for (const double id : ids) {
    if (std::floor(id) != id) m.fail("robot_ids", "a sequence of integers in [0, 65535]");
    c.robot_ids.push_back(static_cast<int>(id));
  }
}

std::string robot_ids_text(const IdentifierConfig& c) {
  return config::format_value(std::vector<double>(c.robot_ids.begin(), c.robot_ids.end()));
}

/// The paper's keys and the team.
void add_paper_keys(config::Section<IdentifierConfig>& s) {
  using I = IdentifierConfig;
  s.choice("mode", &I::mode, kCostModes, "paper (G exactly as published) or improved")
      .number("tau_frames", &I::tau_frames, 1, 1000, "frames", "tau: heading pairs needed")
      .number("buffer_length_frames", &I::buffer_length_frames, 1, 1000, "frames",
              "slots of T_rot / R_rot compared, <= the tracker's")
      .number("image_diagonal_px", &I::image_diagonal_px, 1.0, 100000.0, "px",
              "C_max (1280x720)")
      .flag("include_tentative", &I::include_tentative, "also label tentative tracklets")
      .custom("robot_ids", read_robot_ids, robot_ids_text, "", "",
              "the team (ids as in heading_receiver.robots)", config::Restart::kRestart)
      .number("label_memory_s", &I::label_memory_s, 0.0, 3600.0, "s",
              "a robot unseen this long is lost")
      .number("max_prediction_s", &I::max_prediction_s, 0.0, 60.0, "s",
              "prediction of unseen robots uses velocity for at most this long")
      .number("position_time_constant_s", &I::position_time_constant_s, 0.0, 100.0, "s",
              "low-pass of ground positions")
      .number("velocity_time_constant_s", &I::velocity_time_constant_s, 0.0, 100.0, "s",
              "low-pass of the velocity from filtered positions")
      .number("filter_reset_distance_m", &I::filter_reset_distance_m, 0.0, 1000.0, "m",
              "a measurement this far from the prediction resets the filter");
}

/// improved mode only (docs/identification.md).
void add_improved_keys(config::Section<IdentifierConfig>& s) {
  using I = IdentifierConfig;
  s.note("improved mode, tuned for the network of the identification bar (docs/identification.md)")
      .flag("use_heading_confidence", &I::use_heading_confidence,
            "weight each slot by its heading confidence")
      .number("bound_bonus", &I::bound_bonus, 0.0, 1.0, "",
              "subtracted from G for a robot's current tracklet (hysteresis)")
      .number("hold_cost", &I::hold_cost, 0.0, 1.4, "",
              "G of a robot and its current tracklet without heading evidence")
      .number("rebind_max_distance_m", &I::rebind_max_distance_m, 0.0, 100.0, "m",
              "without heading evidence, a tracklet this close to a remembered robot takes its "
              "label")
      .number("stream_lag_ms", &I::stream_lag_ms, 0.0, 10000.0, "ms",
              "a live stream not covering the frame yet counts with its heading this much "
              "earlier")
      .number("evidence_time_constant_s", &I::evidence_time_constant_s, 0.0, 3600.0, "s",
              "long-term heading evidence per tracklet and robot (0 = off)")
      .number("evidence_delay_ms", &I::evidence_delay_ms, 0.0, 10000.0, "ms",
              "buffer slots this old are final for the long-term evidence")
      .number("heading_error_cap_rad", &I::heading_error_cap_rad, 0.0, kPi, "rad",
              "per-pair error cap of the long-term evidence")
      .number("bind_confirm_frames", &I::bind_confirm_frames, 1, 1000, "frames",
              "a new binding must win this many frames in a row")
      .number("ambiguity_margin", &I::ambiguity_margin, 0.0, 10.0, "",
              "a new heading binding must beat every rival (robot or tracklet) by this much G "
              "(0 = off; 0.05 measured: docs/identification.md)")
      .number("min_heading_weight", &I::min_heading_weight, 0.0, 1.0, "",
              "heading term weight at least this once a pair has long-term evidence (0 = gamma)")
      .number("stale_heading_gate_rad", &I::stale_heading_gate_rad, 0.0, kPi, "rad",
              "stale stream: refuse hold/rebind when seen headings differ this much from the "
              "last broadcast")
      .number("max_mean_heading_error_rad", &I::max_mean_heading_error_rad, 0.0, kPi, "rad",
              "heading gate: a pair whose mean seen-vs-broadcast heading error exceeds this is "
              "not labelled")
      .number("max_robot_speed_mps", &I::max_robot_speed_mps, 0.0, 20.0, "m/s",
              "reachability gate: a remembered robot is no tracklet farther than it could have "
              "walked since last seen (0 = off)")
      .number("reach_margin_m", &I::reach_margin_m, 0.0, 100.0, "m",
              "the reachability gate's constant slack")
      .number("reach_margin_fraction", &I::reach_margin_fraction, 0.0, 10.0, "",
              "the reachability gate's slack per metre of the tracklet's range")
      .number("encounter_overlap", &I::encounter_overlap, 0.0, 1.0, "share of the smaller box",
              "overlapping tracklets withhold labels until headings confirm them (0 = off)");
}

}  // namespace

const config::Section<IdentifierConfig>& identifier_config_schema() {
  static const auto s = [] {
    config::Section<IdentifierConfig> s;
    add_paper_keys(s);
    add_improved_keys(s);
    s.check([](const config::Map& m, IdentifierConfig& c) {
      if (c.tau_frames > c.buffer_length_frames) {
        m.fail("tau_frames",
               "at most buffer_length_frames (" + std::to_string(c.buffer_length_frames) + ")");
      }
    });
    return s;
  }();
  return s;
}

IdentifierConfig parse_identifier_config(const config::Map& m) {
  return identifier_config_schema().parse(m);
}

}  // namespace twinsight::ident
