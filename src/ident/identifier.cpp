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

double low_pass_gain(double dt_s, double time_constant_s) {
  if (time_constant_s <= 0.0) return 1.0;
  if (dt_s <= 0.0) return 0.0;
  return 1.0 - std::exp(-dt_s / time_constant_s);
}

}  // namespace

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
  std::vector<double> fresh_headings;
  for (int j = 0; j < r_all; ++j) {
    const int id = robots[j];
    if (headings.is_stale(id, stamp)) continue;
    newest[j] = headings.heading_at(id, stamp);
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
        if (evidence && improved &&
            mean_heading_error(pairs, weighted) > config_.max_mean_heading_error_rad) {
          g = kNoEvidenceCost;  // evidence disagrees: never this pair, bound or not
        }
      }
      if (improved && !evidence) {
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

  // ---- memory and estimates ----
  robot_of_tracklet_.clear();
  estimates_.clear();
  estimates_.reserve(robots.size());
  for (int j = 0; j < r_all; ++j) {
    const int id = robots[j];
    Memory& mem = memory_[id];
    const int i = tracklet_of_robot[j];
    const IdState before = mem.state;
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
      robot_of_tracklet_[t.id] = id;
      const track::TrackletSample* now =
          t.history.empty() || !t.history.front().detected ? nullptr : &t.history.front();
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
      if (newest[j]) mem.heading_rad = *newest[j];
      if (!remembered) mem.confidence = 0.0;
    }
    if (mem.state == IdState::kLost && before != IdState::kLost) ++stats_.lost_events;

    RobotEstimate e;
    e.robot_id = id;
    e.state = mem.state;
    e.tracklet_id = mem.tracklet_id;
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
