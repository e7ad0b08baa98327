// Scripted synthetic tracklets and heading streams for the identifier tests
// (built by hand, no renderer). Deterministic: fixed seeds.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "twinsight/core/angle.hpp"
#include "twinsight/ident/heading_lookup.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/track/tracklet.hpp"

namespace twinsight::ident::testing {

constexpr TimeNs kT0 = 1'000'000'000;
constexpr TimeNs kDt = 50'000'000;  // 20 fps
inline TimeNs stamp_of(int frame) { return kT0 + frame * kDt; }
inline int frame_of(TimeNs t) { return static_cast<int>((t - kT0 + kDt / 2) / kDt); }

/// Heading lookup scripted per robot: heading(frame) and an optional outage
/// window [begin, end) of frames during which the stream is stale and holds no data.
class ScriptedLookup : public HeadingLookup {
 public:
  std::vector<int> listed;
  std::map<int, std::function<double(int frame)>> streams;
  std::map<int, std::pair<int, int>> outages;
  mutable std::set<int> queried;

  std::vector<int> robots() const override { return listed; }
  std::optional<double> heading_at(int id, TimeNs t) const override {
    queried.insert(id);
    const auto it = streams.find(id);
    if (it == streams.end() || in_outage(id, frame_of(t))) return std::nullopt;
    return wrap_angle(it->second(frame_of(t)));
  }
  bool is_stale(int id, TimeNs now) const override {
    return streams.count(id) == 0 || in_outage(id, frame_of(now));
  }

 private:
  bool in_outage(int id, int frame) const {
    const auto it = outages.find(id);
    return it != outages.end() && frame >= it->second.first && frame < it->second.second;
  }
};

/// One robot, `robot_id`, broadcasting the constant heading `heading_rad`.
inline ScriptedLookup constant_lookup(int robot_id, double heading_rad) {
  ScriptedLookup l;
  l.listed = {robot_id};
  l.streams[robot_id] = [heading_rad](int) { return heading_rad; };
  return l;
}

/// Ground (x forward, y left, m) to pixel, a fixed linear stand-in for the camera.
inline cv::Point2f to_pixel(const cv::Point2d& g) {
  return {static_cast<float>(640.0 - 200.0 * g.y), static_cast<float>(200.0 + 60.0 * g.x)};
}

/// Hand-scripted tracker output: each frame, see() or miss() every live tracklet.
class ScriptedTracks {
 public:
  explicit ScriptedTracks(unsigned seed = 7, int history_frames = 15)
      : rng_(seed), history_frames_(history_frames) {}

  void see(int id, int frame, const cv::Point2d& ground_m, std::optional<double> abs_heading_rad,
           double noise_rad = 0.15, double confidence = 0.8) {
    track::Tracklet& t = tracks_[id];
    t.id = id;
    t.state = track::TrackletState::kConfirmed;
    track::TrackletSample s;
    s.stamp_ns = stamp_of(frame);
    s.detected = true;
    s.pos_px = to_pixel(ground_m);
    s.obs.box = cv::Rect2f(s.pos_px.x - 30.F, s.pos_px.y - 80.F, 60.F, 160.F);
    s.obs.ground_status = GroundStatus::kValid;
    s.obs.ground_xy_m = ground_m;
    if (abs_heading_rad) {
      s.obs.has_heading = true;
      s.obs.abs_heading_rad = wrap_angle(*abs_heading_rad + noise_rad * normal_(rng_));
      s.obs.heading_confidence = confidence;
    }
    push(t, s);
    ++t.hits;
    t.misses = 0;
  }
  void miss(int id, int frame) {
    track::Tracklet& t = tracks_.at(id);
    t.state = track::TrackletState::kLost;
    track::TrackletSample s;
    s.stamp_ns = stamp_of(frame);
    s.pos_px = t.pos_px;
    push(t, s);
    ++t.misses;
  }
  void remove(int id) { tracks_.erase(id); }
  void set_team(int id, TeamVerdict v) { tracks_.at(id).team = v; }
  std::vector<track::Tracklet> list() const {
    std::vector<track::Tracklet> v;
    for (const auto& [id, t] : tracks_) v.push_back(t);
    return v;
  }

 private:
  void push(track::Tracklet& t, const track::TrackletSample& s) {
    t.pos_px = s.pos_px;
    t.box = cv::Rect2f(s.pos_px.x - 30.F, s.pos_px.y - 80.F, 60.F, 160.F);
    ++t.age_frames;
    t.history.push_front(s);
    while (static_cast<int>(t.history.size()) > history_frames_) t.history.pop_back();
  }
  std::map<int, track::Tracklet> tracks_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  int history_frames_;
};

inline const RobotEstimate* find_robot(const std::vector<RobotEstimate>& v, int robot_id) {
  for (const auto& e : v) {
    if (e.robot_id == robot_id) return &e;
  }
  return nullptr;
}

inline int tracklet_of(const std::vector<RobotEstimate>& v, int robot_id) {
  const RobotEstimate* e = find_robot(v, robot_id);
  return e == nullptr ? -2 : e->tracklet_id;
}

/// True when no tracklet carries two labels.
inline bool labels_unique(const std::vector<RobotEstimate>& v) {
  std::set<int> used;
  for (const auto& e : v) {
    if (e.tracklet_id < 0) continue;
    if (!used.insert(e.tracklet_id).second) return false;
  }
  return true;
}

}  // namespace twinsight::ident::testing
