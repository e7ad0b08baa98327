#include "twinsight/net/observer_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twinsight/core/angle.hpp"

namespace twinsight::net {
namespace {

TimeNs ms_to_ns(double ms) { return static_cast<TimeNs>(std::llround(ms * 1e6)); }

/// Per input: how many values it has and which of them are angles.
struct Layout {
  std::size_t dims;
  std::array<bool, 3> angle;
};
constexpr std::array<Layout, kObserverInputs> kLayout = {{
    {1, {true, false, false}},   // heading
    {2, {true, true, false}},    // head joints: pan, tilt
    {2, {true, true, false}},    // trunk: pitch, roll
    {3, {false, false, true}},   // field pose: x, y, theta
}};
constexpr double kMaxCoordinateM = 100.0;

std::array<double, 3> pack(ObserverInput input, const ObserverValues& v) {
  switch (input) {
    case ObserverInput::kHeading: return {v.heading_rad, 0.0, 0.0};
    case ObserverInput::kHeadJoints: return {v.pan_rad, v.tilt_rad, 0.0};
    case ObserverInput::kTrunk: return {v.trunk_pitch_rad, v.trunk_roll_rad, 0.0};
    case ObserverInput::kFieldPose:
    case ObserverInput::kCount: break;
  }
  return {v.field_x_m, v.field_y_m, v.field_theta_rad};
}

void unpack(ObserverInput input, const std::array<double, 3>& a, bool has_cov,
            const std::array<double, 6>& cov, ObserverValues& v) {
  switch (input) {
    case ObserverInput::kHeading: v.heading_rad = a[0]; return;
    case ObserverInput::kHeadJoints: v.pan_rad = a[0]; v.tilt_rad = a[1]; return;
    case ObserverInput::kTrunk: v.trunk_pitch_rad = a[0]; v.trunk_roll_rad = a[1]; return;
    case ObserverInput::kFieldPose:
    case ObserverInput::kCount: break;
  }
  v.field_x_m = a[0];
  v.field_y_m = a[1];
  v.field_theta_rad = a[2];
  v.has_field_cov = has_cov;
  v.field_cov = cov;
}

/// a + f * (b - a), circularly for angles.
std::array<double, 3> blend(const Layout& l, const std::array<double, 3>& a,
                            const std::array<double, 3>& b, double f) {
  std::array<double, 3> r{};
  for (std::size_t i = 0; i < l.dims; ++i) {
    r[i] = l.angle[i] ? wrap_angle(a[i] + f * wrap_angle(b[i] - a[i])) : a[i] + f * (b[i] - a[i]);
  }
  return r;
}

}  // namespace

const char* to_string(ObserverInput i) {
  switch (i) {
    case ObserverInput::kHeading: return "heading";
    case ObserverInput::kHeadJoints: return "head_joints";
    case ObserverInput::kTrunk: return "trunk";
    case ObserverInput::kFieldPose: return "field_pose";
    case ObserverInput::kCount: break;
  }
  return "unknown";
}

const char* to_string(InputStatus s) {
  switch (s) {
    case InputStatus::kFresh: return "fresh";
    case InputStatus::kStale: return "stale";
    case InputStatus::kMissing: return "missing";
  }
  return "unknown";
}

const char* to_string(ObserverAddResult r) {
  switch (r) {
    case ObserverAddResult::kOk: return "ok";
    case ObserverAddResult::kNonFinite: return "non_finite";
    case ObserverAddResult::kOutOfRange: return "out_of_range";
    case ObserverAddResult::kDuplicate: return "duplicate";
    case ObserverAddResult::kClockSuspect: return "clock_suspect";
    case ObserverAddResult::kClockReset: return "clock_reset";
  }
  return "unknown";
}

ObserverStore::ObserverStore(HeadingStoreConfig cfg) : cfg_(cfg) {
  if (cfg_.history_samples < 2 || !(cfg_.stale_after_ms > 0) || !(cfg_.max_gap_ms > 0) ||
      !(cfg_.max_extrapolation_ms >= 0) || !(cfg_.offset_window_ms > 0) ||
      !(cfg_.assumed_min_latency_ms >= 0) || !(cfg_.clock_jump_ms > 0) ||
      cfg_.clock_jump_samples < 1) {
    throw std::invalid_argument("net::ObserverStore: config value out of range");
  }
  for (Channel& c : channels_) {
    c.clock = ClockOffset(ms_to_ns(cfg_.offset_window_ms), ms_to_ns(cfg_.clock_jump_ms),
                          cfg_.clock_jump_samples, ms_to_ns(cfg_.assumed_min_latency_ms));
  }
}

ObserverAddResult ObserverStore::add(ObserverInput input, TimeNs recv_ns, TimeNs sender_stamp_ns,
                                     const ObserverValues& v) {
  const std::size_t idx = static_cast<std::size_t>(input);
  if (idx >= kObserverInputs) return ObserverAddResult::kOutOfRange;
  const Layout& l = kLayout[idx];
  Sample s{sender_stamp_ns, pack(input, v), input == ObserverInput::kFieldPose && v.has_field_cov,
           v.field_cov};
  const std::lock_guard<std::mutex> lock(mutex_);
  ObserverInputCounters& k = counters_.inputs[idx];
  for (std::size_t i = 0; i < l.dims; ++i) {
    const double limit = l.angle[i] ? kTwoPi : kMaxCoordinateM;
    if (!std::isfinite(s.v[i])) {
      ++k.rejected;
      return ObserverAddResult::kNonFinite;
    }
    if (std::abs(s.v[i]) > limit) {
      ++k.rejected;
      return ObserverAddResult::kOutOfRange;
    }
    if (l.angle[i]) s.v[i] = wrap_angle(s.v[i]);
  }
  if (s.has_cov && !std::all_of(s.cov.begin(), s.cov.end(), [](double c) { return std::isfinite(c); })) {
    ++k.rejected;
    return ObserverAddResult::kNonFinite;
  }
  Channel& c = channels_[idx];
  k.last_recv_ns = std::max(k.last_recv_ns, recv_ns);
  ObserverAddResult result = ObserverAddResult::kOk;
  switch (c.clock.observe(recv_ns, recv_ns - sender_stamp_ns)) {
    case ClockCheck::kSuspect:
      ++k.clock_suspect;
      return ObserverAddResult::kClockSuspect;
    case ClockCheck::kJumped:  // the sender's clock jumped: restart the channel
      c.history.clear();
      ++k.clock_resets;
      result = ObserverAddResult::kClockReset;
      break;
    case ClockCheck::kOk:
      break;
  }
  if (c.history.empty() || c.history.back().stamp_ns < sender_stamp_ns) {
    c.history.push_back(s);
  } else {
    const auto it = std::lower_bound(c.history.begin(), c.history.end(), sender_stamp_ns,
                                     [](const Sample& a, TimeNs t) { return a.stamp_ns < t; });
    if (it != c.history.end() && it->stamp_ns == sender_stamp_ns) {
      ++k.duplicates;
      return ObserverAddResult::kDuplicate;
    }
    c.history.insert(it, s);
    ++k.out_of_order;
  }
  while (c.history.size() > static_cast<std::size_t>(cfg_.history_samples)) c.history.pop_front();
  ++k.added;
  return result;
}

InputStatus ObserverStore::value_at(ObserverInput input, TimeNs t_local, Sample& out) const {
  const std::size_t idx = static_cast<std::size_t>(input);
  const Channel& c = channels_[idx];
  if (c.history.empty() || c.clock.empty()) return InputStatus::kMissing;
  if (t_local - counters_.inputs[idx].last_recv_ns > ms_to_ns(cfg_.stale_after_ms)) {
    return InputStatus::kStale;
  }
  const TimeNs offset = *c.clock.offset_ns();
  const TimeNs s = t_local - offset;
  const TimeNs max_gap = ms_to_ns(cfg_.max_gap_ms);
  const TimeNs max_ex = ms_to_ns(cfg_.max_extrapolation_ms);
  const auto& h = c.history;
  const auto it = std::upper_bound(h.begin(), h.end(), s,
                                   [](TimeNs t, const Sample& a) { return t < a.stamp_ns; });
  if (it == h.begin()) {  // before the oldest sample
    if (it->stamp_ns - s > max_ex) return InputStatus::kStale;
    out = *it;
    return InputStatus::kFresh;
  }
  const Sample& a = *(it - 1);
  out = a;
  if (it == h.end()) {  // at or after the newest sample
    const TimeNs dt = s - a.stamp_ns;
    if (dt > max_ex) return InputStatus::kStale;
    if (cfg_.extrapolation == Extrapolation::kLinear && h.size() >= 2 && dt > 0) {
      const Sample& p = *(it - 2);
      const TimeNs span = a.stamp_ns - p.stamp_ns;
      if (span > 0 && span <= max_gap) {
        out.v = blend(kLayout[idx], a.v, p.v, -static_cast<double>(dt) / static_cast<double>(span));
      }
    }
    return InputStatus::kFresh;
  }
  const Sample& b = *it;
  const TimeNs span = b.stamp_ns - a.stamp_ns;
  if (span > max_gap) {  // too far apart: hold the nearer end if close enough
    const TimeNs da = s - a.stamp_ns;
    const TimeNs db = b.stamp_ns - s;
    if (da <= db && da <= max_ex) return InputStatus::kFresh;
    if (db < da && db <= max_ex) {
      out = b;
      return InputStatus::kFresh;
    }
    return InputStatus::kStale;
  }
  out.v = blend(kLayout[idx], a.v, b.v,
                static_cast<double>(s - a.stamp_ns) / static_cast<double>(span));
  return InputStatus::kFresh;
}

ObserverSample ObserverStore::sample_at(TimeNs t_local_ns) {
  ObserverSample out;
  out.t_local_ns = t_local_ns;
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.samples;
  for (std::size_t i = 0; i < kObserverInputs; ++i) {
    const auto input = static_cast<ObserverInput>(i);
    Sample s{};
    const InputStatus st = value_at(input, t_local_ns, s);
    out.status[i] = st;
    ObserverInputCounters& k = counters_.inputs[i];
    k.last_status = st;
    switch (st) {
      case InputStatus::kFresh:
        ++k.frames_fresh;
        unpack(input, s.v, s.has_cov, s.cov, out.values);
        break;
      case InputStatus::kStale: ++k.frames_stale; break;
      case InputStatus::kMissing: ++k.frames_missing; break;
    }
  }
  return out;
}

ObserverStoreCounters ObserverStore::counters() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

}  // namespace twinsight::net
