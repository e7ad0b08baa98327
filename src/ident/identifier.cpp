#include "twinsight/ident/identifier.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <utility>

#include "twinsight/ident/cost_model.hpp"
#include "twinsight/ident/rules.hpp"

namespace twinsight::ident {
namespace {

/// A fresh R_rot[1] becomes the robot's heading and its last broadcast heading.
/// Returns whether there was one.
bool note_broadcast(RobotMemory& mem, const std::optional<double>& newest) {
  if (!newest) return false;
  mem.heading_rad = *newest;
  mem.has_broadcast = true;
  mem.broadcast_heading_rad = *newest;
  return true;
}

}  // namespace

Identifier::Identifier(IdentifierConfig config)
    : config_(std::move(config)),
      model_(make_cost_model(config_)),
      guard_(model_->rules().confirm_frames) {}

int Identifier::robot_for_tracklet(int tracklet_id) const {
  const auto it = robot_of_tracklet_.find(tracklet_id);
  return it == robot_of_tracklet_.end() ? -1 : it->second;
}

std::vector<int> Identifier::team(const HeadingLookup& headings) {
  std::vector<int> robots = headings.robots();
  if (!config_.robot_ids.empty()) {
    for (const int id : robots) {
      if (std::find(config_.robot_ids.begin(), config_.robot_ids.end(), id) ==
          config_.robot_ids.end()) {
        ++stats_.ignored_robot_ids;
      }
    }
    robots = config_.robot_ids;
  }
  std::sort(robots.begin(), robots.end());
  robots.erase(std::unique(robots.begin(), robots.end()), robots.end());
  return robots;
}

void Identifier::note_tracklets(const std::vector<track::Tracklet>& tracklets,
                                const std::vector<const track::Tracklet*>& rows, TimeNs stamp) {
  const ModeRules& rules = model_->rules();
  if (rules.encounter_overlap > 0.0) {
    encounters_.forget_gone(tracklets);
    encounters_.record(rows, rules.encounter_overlap, stamp);
  }
  if (rules.evidence) {
    std::erase_if(evidence_, [&tracklets](const auto& e) {
      return !tracklet_alive(tracklets, e.first.first);
    });
  }
}

Identifier::CostTable Identifier::score(const std::vector<const track::Tracklet*>& rows,
                                        const std::vector<int>& robots,
                                        const std::vector<std::optional<double>>& newest,
                                        double gamma, const HeadingLookup& headings,
                                        TimeNs stamp) {
  const ModeRules& rules = model_->rules();
  const EvidenceParams evidence_params{config_.evidence_time_constant_s,
                                       config_.heading_error_cap_rad,
                                       config_.use_heading_confidence};
  const auto n = static_cast<int>(rows.size());
  const auto r_all = static_cast<int>(robots.size());
  cost_.setConstant(n, r_all, kNoEvidenceCost);
  CostTable table{cost_, std::vector<std::uint8_t>(static_cast<std::size_t>(n) * r_all, 0)};
  std::vector<HeadingPair> scratch;
  for (int i = 0; i < n; ++i) {
    const track::Tracklet& t = *rows[i];
    const cv::Point2f t_pos = newest_position_px(t);
    const std::optional<cv::Point2d> t_ground = newest_ground_m(t);
    for (int j = 0; j < r_all; ++j) {
      const int id = robots[j];
      Evidence* ev = nullptr;
      if (rules.evidence) {
        ev = &evidence_[{t.id, id}];
        accumulate_evidence(*ev, t, headings, id, stamp - rules.evidence_delay_ns,
                            evidence_params);
      }
      const PairContext pair{t,        id,    memory_[id], newest[j], ev, t_ground,
                             t_pos,    headings, gamma,    stamp};
      const PairCost c = model_->cost(pair, scratch);
      if (c.evidence_void) void_evidence(*ev);
      if (c.refusal == PairRefusal::kUnreachable) ++stats_.unreachable_pairs;
      if (c.refusal == PairRefusal::kOpponent) ++stats_.opponent_pairs;
      table.raw(i, j) = c.raw;
      table.by_heading[static_cast<std::size_t>(i) * r_all + j] = c.by_heading ? 1 : 0;
      cost_(i, j) = c.g;
    }
  }
  return table;
}

void Identifier::confirm_bindings(const std::vector<const track::Tracklet*>& rows,
                                  const std::vector<int>& robots, const std::vector<int>& current,
                                  std::vector<int>& row_of_column) {
  std::vector<std::uint8_t> row_taken = taken_rows(row_of_column, rows.size());
  for (std::size_t j = 0; j < robots.size(); ++j) {
    const int i = row_of_column[j];
    const int chosen = i < 0 ? -1 : rows[static_cast<std::size_t>(i)]->id;
    if (guard_.admit(robots[j], chosen, current[j])) continue;
    // Not confirmed yet: no new label; the current tracklet if it is still free.
    row_of_column[j] =
        keep_current_if_free(rows, current[j], static_cast<int>(j), cost_, row_taken);
  }
}

bool Identifier::bind(RobotMemory& mem, int robot_id, const track::Tracklet& t, double raw_g,
                      bool by_heading, const std::optional<double>& newest,
                      const HeadingLookup& headings, TimeNs stamp) {
  if (mem.tracklet_id != t.id) {
    ++stats_.label_changes;
    ++(by_heading ? stats_.heading_bindings : stats_.position_rebinds);
  }
  mem.tracklet_id = t.id;
  mem.has_pixel = true;
  mem.pixel_px = newest_position_px(t);
  bool withheld = false;
  if (const std::optional<TimeNs> since = encounters_.since(t.id)) {
    if (model_->rules().encounter_overlap > 0.0) {
      withheld = !encounter_confirmed(t, *since, robot_id, newest.has_value(), mem, headings,
                                      config_);
      if (!withheld) encounters_.confirm(t.id);
    }
  }
  if (!withheld) robot_of_tracklet_[t.id] = robot_id;
  const track::TrackletSample* now =
      withheld || t.history.empty() || !t.history.front().detected ? nullptr
                                                                    : &t.history.front();
  if (now != nullptr) {
    mem.seen = true;
    mem.last_seen_ns = stamp;
    if (has_ground(*now)) filter_ground(mem, now->obs.ground_xy_m, stamp, config_);
    mem.state = newest ? IdState::kIdentified : IdState::kPositionOnly;
  } else {
    mem.state = IdState::kPredicted;
  }
  if (!note_broadcast(mem, newest) && now != nullptr && has_seen_heading(*now)) {
    mem.heading_rad = now->obs.abs_heading_rad;
  }
  mem.confidence = binding_confidence(raw_g, by_heading);
  return withheld;
}

void Identifier::release(RobotMemory& mem, const std::optional<double>& newest,
                         TimeNs stamp) const {
  mem.tracklet_id = -1;
  const bool kept = remembered(mem, stamp, config_.label_memory_s);
  mem.state = kept ? IdState::kPredicted : IdState::kLost;
  note_broadcast(mem, newest);
  if (!kept) mem.confidence = 0.0;
}

RobotEstimate Identifier::estimate_of(const RobotMemory& mem, int robot_id, bool withheld,
                                      TimeNs stamp) const {
  RobotEstimate e;
  e.robot_id = robot_id;
  e.state = mem.state;
  e.tracklet_id = withheld ? -1 : mem.tracklet_id;
  e.ground_xy_m =
      mem.has_ground ? predict_ground(mem, stamp, config_.max_prediction_s) : cv::Point2d{};
  e.velocity_m_s = mem.velocity_m_s;
  e.heading_rad = mem.heading_rad;
  e.confidence = mem.confidence;
  if (mem.state == IdState::kPredicted && mem.seen) {
    e.confidence = predicted_confidence(mem.confidence, to_seconds(stamp - mem.last_seen_ns),
                                        config_.label_memory_s);
  }
  e.last_seen_ns = mem.seen ? mem.last_seen_ns : 0;
  return e;
}

const std::vector<RobotEstimate>& Identifier::update(const std::vector<track::Tracklet>& tracklets,
                                                     const HeadingLookup& headings, TimeNs stamp) {
  ++stats_.updates;
  const ModeRules& rules = model_->rules();
  const std::vector<int> robots = team(headings);

  // Fresh streams (stream lag included); gamma over them.
  std::vector<std::optional<double>> newest(robots.size());
  std::vector<double> fresh_headings;
  for (std::size_t j = 0; j < robots.size(); ++j) {
    newest[j] = fresh_heading(headings, robots[j], stamp, rules.stream_lag_ns);
    if (newest[j]) fresh_headings.push_back(*newest[j]);
  }
  const double gamma = heading_gamma(fresh_headings);

  const std::vector<const track::Tracklet*> rows =
      usable_rows(tracklets, config_.include_tentative);
  note_tracklets(tracklets, rows, stamp);
  const CostTable table = score(rows, robots, newest, gamma, headings, stamp);

  // Assignment, then the rules on new bindings (ambiguity, confirmation).
  std::vector<int> row_of_column = assign_rows(cost_);
  std::vector<int> current(robots.size());
  for (std::size_t j = 0; j < robots.size(); ++j) current[j] = memory_[robots[j]].tracklet_id;
  stats_.ambiguous_bindings += static_cast<std::uint64_t>(refuse_ambiguous(
      rows, current, table.raw, table.by_heading, rules.ambiguity_margin, row_of_column));
  if (rules.confirm_frames > 1) confirm_bindings(rows, robots, current, row_of_column);

  // Memory and estimates.
  robot_of_tracklet_.clear();
  estimates_.clear();
  estimates_.reserve(robots.size());
  for (std::size_t j = 0; j < robots.size(); ++j) {
    RobotMemory& mem = memory_[robots[j]];
    const int i = row_of_column[j];
    const IdState before = mem.state;
    bool withheld = false;
    if (i >= 0) {
      const auto col = static_cast<int>(j);
      withheld = bind(mem, robots[j], *rows[static_cast<std::size_t>(i)], table.raw(i, col),
                      table.heading_decided(i, col), newest[j], headings, stamp);
    } else {
      release(mem, newest[j], stamp);
    }
    if (mem.state == IdState::kLost && before != IdState::kLost) ++stats_.lost_events;
    estimates_.push_back(estimate_of(mem, robots[j], withheld, stamp));
  }
  return estimates_;
}

}  // namespace twinsight::ident
