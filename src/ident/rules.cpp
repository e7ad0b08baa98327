#include "twinsight/ident/rules.hpp"

#include <algorithm>
#include <cmath>

#include "twinsight/core/angle.hpp"
#include "twinsight/track/assignment.hpp"

namespace twinsight::ident {

// ---- tracklet slots --------------------------------------------------------------

bool has_seen_heading(const track::TrackletSample& s) {
  return s.detected && s.obs.has_heading && s.obs.ground_status != GroundStatus::kAboveHorizon;
}

bool has_ground(const track::TrackletSample& s) {
  return s.detected && s.obs.ground_status == GroundStatus::kValid;
}

cv::Point2f newest_position_px(const track::Tracklet& t) {
  return t.history.empty() ? t.pos_px : t.history.front().pos_px;
}

std::optional<cv::Point2d> newest_ground_m(const track::Tracklet& t) {
  for (const auto& s : t.history) {
    if (has_ground(s)) return s.obs.ground_xy_m;
  }
  return std::nullopt;
}

std::vector<const track::Tracklet*> usable_rows(const std::vector<track::Tracklet>& tracklets,
                                                bool include_tentative) {
  std::vector<const track::Tracklet*> rows;
  for (const auto& t : tracklets) {
    const bool usable = t.state == track::TrackletState::kConfirmed ||
                        t.state == track::TrackletState::kLost ||
                        (include_tentative && t.state == track::TrackletState::kTentative);
    if (usable) rows.push_back(&t);
  }
  return rows;
}

// ---- heading pairs ---------------------------------------------------------------

void stream_pairs(const track::Tracklet& t, std::size_t max_slots, TimeNs after_ns,
                  const HeadingLookup& headings, int robot_id, std::vector<HeadingPair>& out) {
  collect_heading_pairs(
      t, max_slots, after_ns,
      [&headings, robot_id](TimeNs slot_ns) { return headings.heading_at(robot_id, slot_ns); },
      out);
}

void last_broadcast_pairs(const track::Tracklet& t, std::size_t max_slots, TimeNs after_ns,
                          const RobotMemory& memory, std::vector<HeadingPair>& out) {
  collect_heading_pairs(
      t, max_slots, after_ns,
      [&memory](TimeNs) {
        return memory.has_broadcast ? std::optional<double>(memory.broadcast_heading_rad)
                                    : std::nullopt;
      },
      out);
}

// ---- stream lag ------------------------------------------------------------------

std::optional<double> fresh_heading(const HeadingLookup& headings, int robot_id, TimeNs stamp,
                                    TimeNs max_lag_ns) {
  if (headings.is_stale(robot_id, stamp)) return std::nullopt;
  std::optional<double> newest = headings.heading_at(robot_id, stamp);
  for (TimeNs lag = kLagStepNs; !newest && lag <= max_lag_ns; lag += kLagStepNs) {
    newest = headings.heading_at(robot_id, stamp - lag);
  }
  return newest;
}

// ---- heading verdicts ------------------------------------------------------------

HeadingVerdict judge_heading_pairs(const std::vector<HeadingPair>& pairs, int tau_frames,
                                   bool weighted, double gate_rad) {
  if (static_cast<int>(pairs.size()) < tau_frames) return HeadingVerdict::kNone;
  const double mean_rad = mean_heading_error(pairs, weighted);
  if (mean_rad > gate_rad) return HeadingVerdict::kDisagrees;
  return mean_rad <= gate_rad ? HeadingVerdict::kAgrees : HeadingVerdict::kNone;
}

// ---- long-term evidence ----------------------------------------------------------

void accumulate_evidence(Evidence& e, const track::Tracklet& t, const HeadingLookup& headings,
                         int robot_id, TimeNs final_ns, const EvidenceParams& params) {
  for (auto it = t.history.rbegin(); it != t.history.rend(); ++it) {  // oldest first
    const track::TrackletSample& s = *it;
    if (s.stamp_ns <= e.consumed_ns || s.stamp_ns > final_ns) continue;
    e.consumed_ns = s.stamp_ns;
    if (!has_seen_heading(s)) continue;
    const std::optional<double> b = headings.heading_at(robot_id, s.stamp_ns);
    if (!b) continue;
    const double decay =
        e.last_ns == 0 ? 0.0
                       : std::exp(-to_seconds(s.stamp_ns - e.last_ns) / params.time_constant_s);
    const double w = params.weighted ? std::max(s.obs.heading_confidence, 0.05) : 1.0;
    const double d = std::min(angle_distance(s.obs.abs_heading_rad, *b), params.error_cap_rad);
    e.sum_w = e.sum_w * decay + w;
    e.sum_wd = e.sum_wd * decay + w * d;
    e.count = e.count * decay + 1.0;
    e.last_ns = s.stamp_ns;
  }
}

std::optional<double> long_term_mean(const Evidence& e, int tau_frames) {
  if (e.count >= tau_frames && e.sum_w > 0.0) return e.sum_wd / e.sum_w;
  return std::nullopt;
}

bool evidence_contradicted(bool short_term, bool short_term_disagrees,
                           bool long_term_disagrees) {
  return short_term && short_term_disagrees != long_term_disagrees;
}

void void_evidence(Evidence& e) {
  const TimeNs consumed = e.consumed_ns;
  e = Evidence{};
  e.consumed_ns = consumed;
}

// ---- robot memory ----------------------------------------------------------------

double low_pass_gain(double dt_s, double time_constant_s) {
  if (time_constant_s <= 0.0) return 1.0;
  if (dt_s <= 0.0) return 0.0;
  return 1.0 - std::exp(-dt_s / time_constant_s);
}

bool remembered(const RobotMemory& m, TimeNs stamp, double label_memory_s) {
  return m.seen && to_seconds(stamp - m.last_seen_ns) <= label_memory_s;
}

cv::Point2d predict_ground(const RobotMemory& m, TimeNs stamp, double max_prediction_s) {
  const double dt_s = std::clamp(to_seconds(stamp - m.filter_stamp_ns), 0.0, max_prediction_s);
  return m.ground_xy_m + m.velocity_m_s * dt_s;
}

void filter_ground(RobotMemory& m, const cv::Point2d& meas_m, TimeNs stamp,
                   const IdentifierConfig& c) {
  if (!m.has_ground ||
      cv::norm(meas_m - predict_ground(m, stamp, c.max_prediction_s)) >
          c.filter_reset_distance_m) {
    m.has_ground = true;
    m.ground_xy_m = meas_m;
    m.velocity_m_s = {0.0, 0.0};
    m.filter_stamp_ns = stamp;
    return;
  }
  const double dt_s = to_seconds(stamp - m.filter_stamp_ns);
  if (dt_s <= 0.0) return;
  const cv::Point2d before = m.ground_xy_m;
  m.ground_xy_m += low_pass_gain(dt_s, c.position_time_constant_s) * (meas_m - before);
  const cv::Point2d v = (m.ground_xy_m - before) * (1.0 / dt_s);
  m.velocity_m_s += low_pass_gain(dt_s, c.velocity_time_constant_s) * (v - m.velocity_m_s);
  m.filter_stamp_ns = stamp;
}

double position_distance_px(const RobotMemory& m, const cv::Point2f& position_px,
                            double c_max_px) {
  return m.has_pixel ? static_cast<double>(cv::norm(position_px - m.pixel_px)) : c_max_px;
}

// ---- position continuity ---------------------------------------------------------

std::optional<double> continuity_cost(const RobotMemory& m, bool bound,
                                      const std::optional<cv::Point2d>& ground_m, TimeNs stamp,
                                      const IdentifierConfig& c) {
  if (bound) return c.hold_cost;
  if (!remembered(m, stamp, c.label_memory_s) || !m.has_ground || !ground_m ||
      !(c.rebind_max_distance_m > 0)) {
    return std::nullopt;
  }
  const double d_m = cv::norm(*ground_m - predict_ground(m, stamp, c.max_prediction_s));
  if (!(d_m <= c.rebind_max_distance_m)) return std::nullopt;
  return c.hold_cost + 0.5 * d_m / c.rebind_max_distance_m;
}

// ---- gates -----------------------------------------------------------------------

bool reachable(const cv::Point2d& predicted_m, const cv::Point2d& seen_m, double unseen_s,
               double max_speed_mps, double margin_m, double margin_fraction) {
  if (max_speed_mps <= 0.0) return true;
  const double range_m = std::hypot(seen_m.x, seen_m.y);
  const double reach_m =
      max_speed_mps * std::max(0.0, unseen_s) + margin_m + margin_fraction * range_m;
  return cv::norm(seen_m - predicted_m) <= reach_m;
}

bool reachable_from_memory(const RobotMemory& m, const std::optional<cv::Point2d>& seen_m,
                           TimeNs stamp, const IdentifierConfig& c) {
  if (c.max_robot_speed_mps <= 0.0 || !m.seen || !m.has_ground || !seen_m) return true;
  const double unseen_s = to_seconds(stamp - m.last_seen_ns);
  if (unseen_s > c.label_memory_s) return true;  // forgotten: anywhere
  return reachable(predict_ground(m, stamp, c.max_prediction_s), *seen_m, unseen_s,
                   c.max_robot_speed_mps, c.reach_margin_m, c.reach_margin_fraction);
}

bool refused_as_opponent(const track::Tracklet& t) { return t.team == TeamVerdict::kOpponent; }

double with_bound_bonus(double g, double bonus) { return std::max(0.0, g - bonus); }

// ---- encounters ------------------------------------------------------------------

bool boxes_meet(const cv::Rect2f& a, const cv::Rect2f& b, double overlap) {
  const double smaller = std::min(a.area(), b.area());
  return smaller > 0.0 && (a & b).area() > overlap * smaller;
}

bool encounter_confirmed(const track::Tracklet& t, TimeNs since_ns, int robot_id, bool fresh,
                         const RobotMemory& m, const HeadingLookup& headings,
                         const IdentifierConfig& c) {
  std::vector<HeadingPair> pairs;
  if (fresh) {
    stream_pairs(t, t.history.size(), since_ns, headings, robot_id, pairs);
  } else {
    last_broadcast_pairs(t, t.history.size(), since_ns, m, pairs);
  }
  const double gate = fresh ? c.max_mean_heading_error_rad : c.stale_heading_gate_rad;
  return judge_heading_pairs(pairs, c.tau_frames, c.use_heading_confidence, gate) ==
         HeadingVerdict::kAgrees;
}

// ---- assignment ------------------------------------------------------------------

std::vector<int> assign_rows(const Eigen::MatrixXd& cost) {
  const auto n = static_cast<int>(cost.rows());
  const auto r_all = static_cast<int>(cost.cols());
  std::vector<int> row_of_column(static_cast<std::size_t>(r_all), -1);
  if (n == 0 || r_all == 0) return row_of_column;
  const std::vector<int> col = track::solve_assignment(cost);
  for (int i = 0; i < n && i < static_cast<int>(col.size()); ++i) {
    const int j = col[i];
    if (j >= 0 && j < r_all && cost(i, j) < kNoEvidenceCost) row_of_column[j] = i;
  }
  return row_of_column;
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

std::vector<std::uint8_t> taken_rows(const std::vector<int>& row_of_column, std::size_t rows) {
  std::vector<std::uint8_t> taken(rows, 0);
  for (const int i : row_of_column) {
    if (i >= 0) taken[static_cast<std::size_t>(i)] = 1;
  }
  return taken;
}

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

int refuse_ambiguous(const std::vector<const track::Tracklet*>& rows,
                     const std::vector<int>& current_tracklet, const Eigen::MatrixXd& raw,
                     const std::vector<std::uint8_t>& by_heading, double margin,
                     std::vector<int>& row_of_column) {
  if (margin <= 0.0) return 0;
  const auto r_all = static_cast<int>(row_of_column.size());
  std::vector<std::uint8_t> row_taken = taken_rows(row_of_column, rows.size());
  int refused = 0;
  for (int j = 0; j < r_all; ++j) {
    const int i = row_of_column[j];
    if (i < 0 || rows[i]->id == current_tracklet[j]) continue;  // no new binding
    if (by_heading[static_cast<std::size_t>(i) * r_all + j] == 0) continue;
    if (unambiguous(raw, i, j, margin)) continue;
    ++refused;
    row_of_column[j] = keep_current_if_free(rows, current_tracklet[j], j, raw, row_taken);
  }
  return refused;
}

// ---- confidences -----------------------------------------------------------------

double binding_confidence(double raw_g, bool by_heading) {
  return by_heading ? std::clamp(1.0 - raw_g, 0.0, 1.0) : 0.5 * std::clamp(2.0 - raw_g, 0.0, 1.0);
}

double predicted_confidence(double confidence, double unseen_s, double label_memory_s) {
  const double memory_s = std::max(label_memory_s, 1e-9);
  return confidence * std::clamp(1.0 - unseen_s / memory_s, 0.0, 1.0);
}

}  // namespace twinsight::ident
