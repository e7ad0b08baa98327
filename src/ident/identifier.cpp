#include "twinsight/ident/identifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "twinsight/core/angle.hpp"
#include "twinsight/track/assignment.hpp"

namespace twinsight::ident {
namespace {

/// T_rot[k] is valid: a detection with a heading whose absolute heading is
/// defined (the bearing needs a ground point that is not above the horizon).
bool has_seen_heading(const track::TrackletSample& s) {
  return s.detected && s.obs.has_heading && s.obs.ground_status != GroundStatus::kAboveHorizon;
}

bool has_ground(const track::TrackletSample& s) {
  return s.detected && s.obs.ground_status == GroundStatus::kValid;
}

/// T_pos[1]: the newest slot's filtered centre (the tracklet's centre if no history).
cv::Point2f newest_position_px(const track::Tracklet& t) {
  return t.history.empty() ? t.pos_px : t.history.front().pos_px;
}

/// The newest ground point of the tracklet within its buffer, if any.
std::optional<cv::Point2d> newest_ground_m(const track::Tracklet& t) {
  for (const auto& s : t.history) {
    if (has_ground(s)) return s.obs.ground_xy_m;
  }
  return std::nullopt;
}

/// Step of the probe for a stream's newest covered heading (stream_lag_ms).
constexpr TimeNs kLagStepNs = 20'000'000;

double low_pass_gain(double dt_s, double time_constant_s) {
  if (time_constant_s <= 0.0) return 1.0;
  if (dt_s <= 0.0) return 0.0;
  return 1.0 - std::exp(-dt_s / time_constant_s);
}

/// The row of tracklet `tracklet_id` when no robot took it and it may be robot column
/// `j`'s (g < kNoEvidenceCost); marks it taken. -1 otherwise.
int keep_current_if_free(const std::vector<const track::Tracklet*>& rows, int tracklet_id, int j,
                         const Eigen::MatrixXd& g, std::vector<std::uint8_t>& row_taken) {
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k]->id != tracklet_id || row_taken[k] != 0) continue;
    if (g(static_cast<Eigen::Index>(k), j) >= kNoEvidenceCost) return -1;
    row_taken[k] = 1;
    return static_cast<int>(k);
  }
  return -1;
}

}  // namespace

bool reachable(const cv::Point2d& predicted_m, const cv::Point2d& seen_m, double unseen_s,
               double max_speed_mps, double margin_m, double margin_fraction) {
  if (max_speed_mps <= 0.0) return true;
  const double range_m = std::hypot(seen_m.x, seen_m.y);
  const double reach_m =
      max_speed_mps * std::max(0.0, unseen_s) + margin_m + margin_fraction * range_m;
  return cv::norm(seen_m - predicted_m) <= reach_m;
}

bool unambiguous(const Eigen::MatrixXd& g, int i, int j, double margin) {
  if (margin <= 0.0) return true;
  const double limit = g(i, j) + margin;
  for (int k = 0; k < g.cols(); ++k) {
    if (k != j && g(i, k) < limit) return false;
  }
  for (int l = 0; l < g.rows(); ++l) {
    if (l != i && g(l, j) < limit) return false;
  }
  return true;
}

double heading_gamma(const std::vector<double>& newest_headings_rad) {
  const std::size_t r = newest_headings_rad.size();
  if (r < 2) return 0.5;
  double min_d = kPi;
  for (std::size_t a = 0; a < r; ++a) {
    for (std::size_t b = a + 1; b < r; ++b) {
      min_d = std::min(min_d, angle_distance(newest_headings_rad[a], newest_headings_rad[b]));
    }
  }
  return std::clamp(static_cast<double>(r) / kTwoPi * min_d, 0.0, 1.0);
}

double mean_heading_error(const std::vector<HeadingPair>& pairs, bool weighted) {
  if (pairs.empty()) return 0.0;
  double sum = 0.0;
  double sum_w = 0.0;
  double sum_plain = 0.0;
  for (const auto& p : pairs) {
    const double d = angle_distance(p.seen_rad, p.broadcast_rad);
    const double w = std::max(p.weight, 0.0);
    sum += w * d;
    sum_w += w;
    sum_plain += d;
  }
  if (weighted && sum_w > 0.0) return sum / sum_w;
  return sum_plain / static_cast<double>(pairs.size());
}

double identification_cost(const std::vector<HeadingPair>& pairs, double gamma,
                           double position_distance_px, double c_max_px, int tau_frames,
                           bool weighted) {
  const int d_i = static_cast<int>(pairs.size());
  if (d_i < tau_frames || d_i == 0) return kNoEvidenceCost;
  // gamma/(pi D) sum d == gamma/pi * mean d.
  const double heading_term = gamma / kPi * mean_heading_error(pairs, weighted);
  const double position_ratio = std::clamp(position_distance_px / c_max_px, 0.0, 1.0);
  return heading_term + (1.0 - gamma) * position_ratio;
}

Identifier::Identifier(IdentifierConfig config) : config_(std::move(config)) {}

int Identifier::robot_for_tracklet(int tracklet_id) const {
  const auto it = robot_of_tracklet_.find(tracklet_id);
  return it == robot_of_tracklet_.end() ? -1 : it->second;
}

void Identifier::accumulate(Evidence& e, const track::Tracklet& t, int robot_id,
                            const HeadingLookup& headings, TimeNs stamp) const {
  const TimeNs final_ns =
      stamp - static_cast<TimeNs>(std::llround(config_.evidence_delay_ms * 1e6));
  const bool weighted = config_.use_heading_confidence;
  for (auto it = t.history.rbegin(); it != t.history.rend(); ++it) {  // oldest first
    const track::TrackletSample& s = *it;
    if (s.stamp_ns <= e.consumed_ns || s.stamp_ns > final_ns) continue;
    e.consumed_ns = s.stamp_ns;
    if (!has_seen_heading(s)) continue;
    const std::optional<double> b = headings.heading_at(robot_id, s.stamp_ns);
    if (!b) continue;
    const double decay =
        e.last_ns == 0
            ? 0.0
            : std::exp(-to_seconds(s.stamp_ns - e.last_ns) / config_.evidence_time_constant_s);
    const double w = weighted ? std::max(s.obs.heading_confidence, 0.05) : 1.0;
    const double d =
        std::min(angle_distance(s.obs.abs_heading_rad, *b), config_.heading_error_cap_rad);
    e.sum_w = e.sum_w * decay + w;
    e.sum_wd = e.sum_wd * decay + w * d;
    e.count = e.count * decay + 1.0;
    e.last_ns = s.stamp_ns;
  }
}

void Identifier::refuse_ambiguous(const std::vector<const track::Tracklet*>& rows,
                                  const std::vector<int>& robots, const Eigen::MatrixXd& raw,
                                  const std::vector<std::uint8_t>& by_heading,
                                  std::vector<int>& tracklet_of_robot) {
  if (config_.ambiguity_margin <= 0.0) return;
  const int r_all = static_cast<int>(robots.size());
  const int n = static_cast<int>(rows.size());
  std::vector<std::uint8_t> row_taken(static_cast<std::size_t>(n), 0);
  for (const int i : tracklet_of_robot) {
    if (i >= 0) row_taken[static_cast<std::size_t>(i)] = 1;
  }
  for (int j = 0; j < r_all; ++j) {
    const int i = tracklet_of_robot[j];
    const Memory& mem = memory_[robots[j]];
    if (i < 0 || rows[i]->id == mem.tracklet_id) continue;  // no new binding
    if (by_heading[static_cast<std::size_t>(i) * r_all + j] == 0) continue;
    if (unambiguous(raw, i, j, config_.ambiguity_margin)) continue;
    ++stats_.ambiguous_bindings;
    tracklet_of_robot[j] = keep_current_if_free(rows, mem.tracklet_id, j, raw, row_taken);
  }
}

bool Identifier::label_withheld(const track::Tracklet& t, int robot_id, bool fresh,
                                const Memory& mem, const HeadingLookup& headings) {
  const auto enc = encounter_ns_.find(t.id);
  if (enc == encounter_ns_.end()) return false;
  std::vector<HeadingPair> pairs;
  for (const track::TrackletSample& s : t.history) {  // newest first
    if (s.stamp_ns <= enc->second) break;
    if (!has_seen_heading(s)) continue;
    if (fresh) {
      const std::optional<double> b = headings.heading_at(robot_id, s.stamp_ns);
      if (b) pairs.push_back({s.obs.abs_heading_rad, *b, s.obs.heading_confidence});
    } else if (mem.has_broadcast) {
      pairs.push_back({s.obs.abs_heading_rad, mem.broadcast_heading_rad,
                       s.obs.heading_confidence});
    }
  }
  const double gate =
      fresh ? config_.max_mean_heading_error_rad : config_.stale_heading_gate_rad;
  const bool confirmed = static_cast<int>(pairs.size()) >= config_.tau_frames &&
                         mean_heading_error(pairs, config_.use_heading_confidence) <= gate;
  if (confirmed) encounter_ns_.erase(enc);
  return !confirmed;
}

bool Identifier::reachable_pair(const Memory& m, const std::optional<cv::Point2d>& seen_m,
                                TimeNs stamp) const {
  if (config_.max_robot_speed_mps <= 0.0 || !m.seen || !m.has_ground || !seen_m) return true;
  const double unseen_s = to_seconds(stamp - m.last_seen_ns);
  if (unseen_s > config_.label_memory_s) return true;  // forgotten: anywhere
  return reachable(predict(m, stamp), *seen_m, unseen_s, config_.max_robot_speed_mps,
                   config_.reach_margin_m, config_.reach_margin_fraction);
}

cv::Point2d Identifier::predict(const Memory& m, TimeNs stamp) const {
  const double dt_s =
      std::clamp(to_seconds(stamp - m.filter_stamp_ns), 0.0, config_.max_prediction_s);
  return m.ground_xy_m + m.velocity_m_s * dt_s;
}

void Identifier::filter_ground(Memory& m, const cv::Point2d& meas, TimeNs stamp) const {
  if (!m.has_ground || cv::norm(meas - predict(m, stamp)) > config_.filter_reset_distance_m) {
    m.has_ground = true;
    m.ground_xy_m = meas;
    m.velocity_m_s = {0.0, 0.0};
    m.filter_stamp_ns = stamp;
    return;
  }
  const double dt_s = to_seconds(stamp - m.filter_stamp_ns);
  if (dt_s <= 0.0) return;
  const cv::Point2d before = m.ground_xy_m;
  m.ground_xy_m += low_pass_gain(dt_s, config_.position_time_constant_s) * (meas - before);
  const cv::Point2d v = (m.ground_xy_m - before) * (1.0 / dt_s);
  m.velocity_m_s += low_pass_gain(dt_s, config_.velocity_time_constant_s) * (v - m.velocity_m_s);
  m.filter_stamp_ns = stamp;
}

const std::vector<RobotEstimate>& Identifier::update(const std::vector<track::Tracklet>& tracklets,
                                                     const HeadingLookup& headings, TimeNs stamp) {
  ++stats_.updates;
  const bool improved = config_.mode == CostMode::kImproved;

  // ---- robots (columns), sorted by id ----
  // The configured team when set (lookup ids outside it are ignored and counted),
  // else whatever the lookup lists.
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
  const int r_all = static_cast<int>(robots.size());

  // Fresh streams: not stale and covering this frame. gamma over them (r).
  std::vector<std::optional<double>> newest(robots.size());
  const auto max_lag = static_cast<TimeNs>(std::llround(config_.stream_lag_ms * 1e6));
  std::vector<double> fresh_headings;
  for (int j = 0; j < r_all; ++j) {
    const int id = robots[j];
    if (headings.is_stale(id, stamp)) continue;
    newest[j] = headings.heading_at(id, stamp);
    // Improved: a fresh stream that does not cover the frame stamp yet (latency)
    // stands in with its newest covered heading up to stream_lag_ms earlier.
    for (TimeNs lag = kLagStepNs; improved && !newest[j] && lag <= max_lag; lag += kLagStepNs) {
      newest[j] = headings.heading_at(id, stamp - lag);
    }
    if (newest[j]) fresh_headings.push_back(*newest[j]);
  }
  const double gamma = heading_gamma(fresh_headings);

  // ---- tracklets (rows) ----
  std::vector<const track::Tracklet*> rows;
  for (const auto& t : tracklets) {
    const bool usable = t.state == track::TrackletState::kConfirmed ||
                        t.state == track::TrackletState::kLost ||
                        (config_.include_tentative && t.state == track::TrackletState::kTentative);
    if (usable) rows.push_back(&t);
  }
  const int n = static_cast<int>(rows.size());

  // Encounters: overlapping tracklets (the tracker may swap them) withhold their labels
  // until heading pairs seen afterwards confirm them (improved).
  const bool use_encounters = improved && config_.encounter_overlap > 0.0;
  if (use_encounters) {
    for (auto it = encounter_ns_.begin(); it != encounter_ns_.end();) {
      const int tid = it->first;
      const bool alive = std::any_of(tracklets.begin(), tracklets.end(),
                                     [tid](const track::Tracklet& t) { return t.id == tid; });
      it = alive ? std::next(it) : encounter_ns_.erase(it);
    }
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        const cv::Rect2f& ba = rows[a]->box;
        const cv::Rect2f& bb = rows[b]->box;
        const double smaller = std::min(ba.area(), bb.area());
        if (smaller > 0.0 && (ba & bb).area() > config_.encounter_overlap * smaller) {
          encounter_ns_[rows[a]->id] = stamp;
          encounter_ns_[rows[b]->id] = stamp;
        }
      }
    }
  }

  const bool use_evidence = improved && config_.evidence_time_constant_s > 0.0;
  if (use_evidence) {  // forget the evidence of tracklets that are gone
    for (auto it = evidence_.begin(); it != evidence_.end();) {
      const int tid = it->first.first;
      const bool alive = std::any_of(tracklets.begin(), tracklets.end(),
                                     [tid](const track::Tracklet& t) { return t.id == tid; });
      it = alive ? std::next(it) : evidence_.erase(it);
    }
  }

  // ---- cost matrix G ----
  cost_.setConstant(n, r_all, kNoEvidenceCost);
  Eigen::MatrixXd raw = cost_;  // G before bonus (confidence)
  std::vector<std::uint8_t> by_heading(static_cast<std::size_t>(n) * r_all, 0);
  std::vector<HeadingPair> pairs;
  for (int i = 0; i < n; ++i) {
    const track::Tracklet& t = *rows[i];
    const cv::Point2f t_pos = newest_position_px(t);
    const std::optional<cv::Point2d> t_ground = newest_ground_m(t);
    const std::size_t slots = std::min<std::size_t>(
        t.history.size(), static_cast<std::size_t>(config_.buffer_length_frames));
    for (int j = 0; j < r_all; ++j) {
      const int id = robots[j];
      Memory& mem = memory_[id];
      const bool bound = mem.tracklet_id == t.id;
      double g = kNoEvidenceCost;
      bool evidence = false;
      Evidence* ev = nullptr;
      if (use_evidence) {
        ev = &evidence_[{t.id, id}];
        accumulate(*ev, t, id, headings, stamp);
      }
      if (newest[j]) {
        pairs.clear();
        for (std::size_t k = 0; k < slots; ++k) {
          const auto& s = t.history[k];
          if (!has_seen_heading(s)) continue;
          const std::optional<double> b = headings.heading_at(id, s.stamp_ns);
          if (!b) continue;
          pairs.push_back({s.obs.abs_heading_rad, *b, s.obs.heading_confidence});
        }
        const double pos_px = mem.has_pixel ? static_cast<double>(cv::norm(t_pos - mem.pixel_px))
                                            : config_.image_diagonal_px;
        const bool weighted = improved && config_.use_heading_confidence;
        g = identification_cost(pairs, gamma, pos_px, config_.image_diagonal_px, config_.tau_frames,
                                weighted);
        evidence = g < kNoEvidenceCost;
        const bool short_term = evidence && improved;  // buffer holds tau pairs
        const bool short_term_disagrees =
            short_term && mean_heading_error(pairs, weighted) > config_.max_mean_heading_error_rad;
        if (ev != nullptr && ev->count >= config_.tau_frames && ev->sum_w > 0.0) {
          const double m = ev->sum_wd / ev->sum_w;
          const bool long_term_disagrees = m > config_.max_mean_heading_error_rad;
          if (short_term && short_term_disagrees != long_term_disagrees) {
            // The buffer contradicts the long-term verdict (e.g. the tracker swapped
            // robots): the old evidence is void, the buffer decides this frame.
            const TimeNs consumed = ev->consumed_ns;
            *ev = Evidence{};
            ev->consumed_ns = consumed;
          } else {
            // Long-term evidence replaces the buffer mean in the heading term.
            const double w = std::max(gamma, config_.min_heading_weight);
            g = w / kPi * m +
                (1.0 - w) * std::clamp(pos_px / config_.image_diagonal_px, 0.0, 1.0);
            evidence = true;
            if (long_term_disagrees) g = kNoEvidenceCost;
          }
        }
        if (short_term_disagrees) g = kNoEvidenceCost;  // evidence disagrees: never this pair
      }
      bool stale_disagrees = false;
      if (improved && !evidence && !newest[j] && mem.has_broadcast &&
          config_.stale_heading_gate_rad < kPi) {
        // No fresh stream: the seen headings against the last broadcast one.
        pairs.clear();
        for (std::size_t k = 0; k < slots; ++k) {
          const auto& s = t.history[k];
          if (has_seen_heading(s)) {
            pairs.push_back({s.obs.abs_heading_rad, mem.broadcast_heading_rad,
                             s.obs.heading_confidence});
          }
        }
        stale_disagrees = static_cast<int>(pairs.size()) >= config_.tau_frames &&
                          mean_heading_error(pairs, config_.use_heading_confidence) >
                              config_.stale_heading_gate_rad;
      }
      if (improved && !evidence && !stale_disagrees) {
        // Position continuity: hold the current tracklet, or take an unlabelled
        // one near the remembered robot's predicted ground position.
        const bool remembered =
            mem.seen && to_seconds(stamp - mem.last_seen_ns) <= config_.label_memory_s;
        if (bound) {
          g = config_.hold_cost;
        } else if (remembered && mem.has_ground && t_ground && config_.rebind_max_distance_m > 0) {
          const double d_m = cv::norm(*t_ground - predict(mem, stamp));
          if (d_m <= config_.rebind_max_distance_m) {
            g = config_.hold_cost + 0.5 * d_m / config_.rebind_max_distance_m;
          }
        }
      }
      if (improved && !bound && g < kNoEvidenceCost && !reachable_pair(mem, t_ground, stamp)) {
        ++stats_.unreachable_pairs;
        g = kNoEvidenceCost;
      }
      if (improved && g < kNoEvidenceCost && t.team == TeamVerdict::kOpponent) {
        ++stats_.opponent_pairs;  // the other team's colour: never a teammate's label
        g = kNoEvidenceCost;
      }
      raw(i, j) = g;
      by_heading[static_cast<std::size_t>(i) * r_all + j] = evidence && g < kNoEvidenceCost;
      if (improved && bound && g < kNoEvidenceCost) g = std::max(0.0, g - config_.bound_bonus);
      cost_(i, j) = g;
    }
  }

  // ---- assignment ----
  std::vector<int> tracklet_of_robot(robots.size(), -1);  // row index
  if (n > 0 && r_all > 0) {
    const std::vector<int> col = track::solve_assignment(cost_);
    for (int i = 0; i < n && i < static_cast<int>(col.size()); ++i) {
      const int j = col[i];
      if (j >= 0 && j < r_all && cost_(i, j) < kNoEvidenceCost) tracklet_of_robot[j] = i;
    }
  }

  if (improved) refuse_ambiguous(rows, robots, raw, by_heading, tracklet_of_robot);

  // ---- confirmation of new bindings (improved) ----
  if (improved && config_.bind_confirm_frames > 1) {
    std::vector<std::uint8_t> row_taken(static_cast<std::size_t>(n), 0);
    for (const int i : tracklet_of_robot) {
      if (i >= 0) row_taken[static_cast<std::size_t>(i)] = 1;
    }
    for (int j = 0; j < r_all; ++j) {
      const int id = robots[j];
      const int i = tracklet_of_robot[j];
      const Memory& mem = memory_[id];
      if (i < 0 || rows[i]->id == mem.tracklet_id) {
        pending_.erase(id);
        continue;
      }
      auto& p = pending_[id];
      if (p.first != rows[i]->id) p = {rows[i]->id, 0};
      if (++p.second >= config_.bind_confirm_frames) {
        pending_.erase(id);
        continue;
      }
      // Not confirmed yet: no new label; the current tracklet if it is still free.
      tracklet_of_robot[j] = keep_current_if_free(rows, mem.tracklet_id, j, cost_, row_taken);
    }
  }

  // ---- memory and estimates ----
  robot_of_tracklet_.clear();
  estimates_.clear();
  estimates_.reserve(robots.size());
  for (int j = 0; j < r_all; ++j) {
    const int id = robots[j];
    Memory& mem = memory_[id];
    const int i = tracklet_of_robot[j];
    const IdState before = mem.state;
    bool withheld = false;
    if (i >= 0) {
      const track::Tracklet& t = *rows[i];
      if (mem.tracklet_id != t.id) {
        ++stats_.label_changes;
        if (by_heading[static_cast<std::size_t>(i) * r_all + j]) {
          ++stats_.heading_bindings;
        } else {
          ++stats_.position_rebinds;
        }
      }
      mem.tracklet_id = t.id;
      mem.has_pixel = true;
      mem.pixel_px = newest_position_px(t);
      withheld = use_encounters && label_withheld(t, id, newest[j].has_value(), mem, headings);
      if (!withheld) robot_of_tracklet_[t.id] = id;
      const track::TrackletSample* now =
          withheld || t.history.empty() || !t.history.front().detected ? nullptr
                                                                        : &t.history.front();
      if (now != nullptr) {
        mem.seen = true;
        mem.last_seen_ns = stamp;
        if (has_ground(*now)) filter_ground(mem, now->obs.ground_xy_m, stamp);
        mem.state = newest[j] ? IdState::kIdentified : IdState::kPositionOnly;
      } else {
        mem.state = IdState::kPredicted;
      }
      if (newest[j]) {
        mem.heading_rad = *newest[j];
        mem.has_broadcast = true;
        mem.broadcast_heading_rad = *newest[j];
      } else if (now != nullptr && has_seen_heading(*now)) {
        mem.heading_rad = now->obs.abs_heading_rad;
      }
      const double g = raw(i, j);
      mem.confidence = by_heading[static_cast<std::size_t>(i) * r_all + j]
                           ? std::clamp(1.0 - g, 0.0, 1.0)
                           : 0.5 * std::clamp(2.0 - g, 0.0, 1.0);
    } else {
      mem.tracklet_id = -1;
      const bool remembered =
          mem.seen && to_seconds(stamp - mem.last_seen_ns) <= config_.label_memory_s;
      mem.state = remembered ? IdState::kPredicted : IdState::kLost;
      if (newest[j]) {
        mem.heading_rad = *newest[j];
        mem.has_broadcast = true;
        mem.broadcast_heading_rad = *newest[j];
      }
      if (!remembered) mem.confidence = 0.0;
    }
    if (mem.state == IdState::kLost && before != IdState::kLost) ++stats_.lost_events;

    RobotEstimate e;
    e.robot_id = id;
    e.state = mem.state;
    e.tracklet_id = withheld ? -1 : mem.tracklet_id;
    e.ground_xy_m = mem.has_ground ? predict(mem, stamp) : cv::Point2d{};
    e.velocity_m_s = mem.velocity_m_s;
    e.heading_rad = mem.heading_rad;
    e.confidence = mem.confidence;
    if (mem.state == IdState::kPredicted && mem.seen) {
      const double unseen_s = to_seconds(stamp - mem.last_seen_ns);
      const double memory_s = std::max(config_.label_memory_s, 1e-9);
      e.confidence = mem.confidence * std::clamp(1.0 - unseen_s / memory_s, 0.0, 1.0);
    }
    e.last_seen_ns = mem.seen ? mem.last_seen_ns : 0;
    estimates_.push_back(e);
  }
  return estimates_;
}

}  // namespace twinsight::ident
