#include "twinsight/net/heading_store.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "twinsight/core/angle.hpp"

namespace twinsight::net {
namespace {
TimeNs ms_to_ns(double ms) { return static_cast<TimeNs>(std::llround(ms * 1e6)); }
}  // namespace

namespace {
const config::Choices<Extrapolation> kExtrapolations = {{"hold", Extrapolation::kHold},
                                                        {"linear", Extrapolation::kLinear}};
}  // namespace

const config::Section<HeadingStoreConfig>& heading_store_config_schema() {
  using H = HeadingStoreConfig;
  static const auto s =
      config::Section<H>()
          .number("history_samples", &H::history_samples, 2, 100000, "samples",
                  "kept per robot")
          .number("stale_after_ms", &H::stale_after_ms, 1.0, 3.6e6, "ms",
                  "no sample for this long: stream stale")
          .number("max_gap_ms", &H::max_gap_ms, 1.0, 60000.0, "ms",
                  "interpolate only between samples this close")
          .number("max_extrapolation_ms", &H::max_extrapolation_ms, 0.0, 60000.0, "ms",
                  "beyond the newest sample by at most this")
          .choice("extrapolation", &H::extrapolation, kExtrapolations,
                  "beyond the newest sample: its heading (hold) or its rate too (linear)")
          .number("offset_window_ms", &H::offset_window_ms, 1.0, 3.6e6, "ms",
                  "sliding window of the clock offset estimate")
          .number("assumed_min_latency_ms", &H::assumed_min_latency_ms, 0.0, 10000.0, "ms",
                  "L_min subtracted from the offset estimate")
          .number("clock_jump_ms", &H::clock_jump_ms, 1.0, 3.6e6, "ms",
                  "a delay this far from the estimate is a sender clock jump")
          .number("clock_jump_samples", &H::clock_jump_samples, 1, 1000, "samples",
                  "consecutive late samples before the estimate restarts");
  return s;
}

HeadingStoreConfig parse_heading_store_config(const config::Map& m) {
  return heading_store_config_schema().parse(m);
}

HeadingStore::HeadingStore(HeadingStoreConfig cfg) : cfg_(cfg) {
  if (cfg_.history_samples < 2 || !(cfg_.stale_after_ms > 0) || !(cfg_.max_gap_ms > 0) ||
      !(cfg_.max_extrapolation_ms >= 0) || !(cfg_.offset_window_ms > 0) ||
      !(cfg_.assumed_min_latency_ms >= 0) || !(cfg_.clock_jump_ms > 0) ||
      cfg_.clock_jump_samples < 1) {
    throw std::invalid_argument("net::HeadingStore: config value out of range");
  }
}

AddResult HeadingStore::add(int robot_id, TimeNs recv_ns, TimeNs sender_stamp_ns,
                            double heading_rad) {
  if (!std::isfinite(heading_rad)) {
    ++counters_.rejected_non_finite;
    return AddResult::kNonFinite;
  }
  if (std::abs(heading_rad) > kTwoPi) {
    ++counters_.rejected_out_of_range;
    return AddResult::kOutOfRange;
  }
  Robot& r = robots_
                 .try_emplace(robot_id,
                              Robot{{}, ClockOffset(ms_to_ns(cfg_.offset_window_ms),
                                                    ms_to_ns(cfg_.clock_jump_ms),
                                                    cfg_.clock_jump_samples,
                                                    ms_to_ns(cfg_.assumed_min_latency_ms)),
                                    0})
                 .first->second;
  r.last_recv_ns = std::max(r.last_recv_ns, recv_ns);
  AddResult result = AddResult::kOk;
  switch (r.clock.observe(recv_ns, recv_ns - sender_stamp_ns)) {
    case ClockCheck::kSuspect:
      ++counters_.clock_suspect;
      return AddResult::kClockSuspect;
    case ClockCheck::kJumped:  // the sender's clock jumped: its old samples are void
      r.history.clear();
      ++counters_.clock_resets;
      result = AddResult::kClockReset;
      break;
    case ClockCheck::kOk:
      break;
  }

  // Sorted insert by sender stamp.
  const Sample s{sender_stamp_ns, wrap_angle(heading_rad)};
  if (r.history.empty() || r.history.back().stamp_ns < sender_stamp_ns) {
    r.history.push_back(s);
  } else {
    const auto it = std::lower_bound(
        r.history.begin(), r.history.end(), sender_stamp_ns,
        [](const Sample& a, TimeNs t) { return a.stamp_ns < t; });
    if (it != r.history.end() && it->stamp_ns == sender_stamp_ns) {
      ++counters_.duplicates;
      return AddResult::kDuplicate;
    }
    r.history.insert(it, s);
    ++counters_.out_of_order;
  }
  while (r.history.size() > static_cast<std::size_t>(cfg_.history_samples)) {
    r.history.pop_front();
  }
  ++counters_.added;
  return result;
}

std::optional<double> HeadingStore::heading_at(int robot_id, TimeNs t_local) const {
  const auto rit = robots_.find(robot_id);
  if (rit == robots_.end() || rit->second.history.empty() || rit->second.clock.empty()) {
    return std::nullopt;
  }
  const Robot& r = rit->second;
  const TimeNs offset = *r.clock.offset_ns();
  const TimeNs s = t_local - offset;  // sender time
  const TimeNs max_gap = ms_to_ns(cfg_.max_gap_ms);
  const TimeNs max_ex = ms_to_ns(cfg_.max_extrapolation_ms);
  const auto& h = r.history;
  const auto it = std::upper_bound(h.begin(), h.end(), s,
                                   [](TimeNs t, const Sample& a) { return t < a.stamp_ns; });
  if (it == h.begin()) {  // before the oldest sample
    if (it->stamp_ns - s <= max_ex) return it->heading_rad;
    return std::nullopt;
  }
  const Sample& a = *(it - 1);
  if (it == h.end()) {  // at or after the newest sample
    const TimeNs dt = s - a.stamp_ns;
    if (dt > max_ex) return std::nullopt;
    if (cfg_.extrapolation == Extrapolation::kLinear && h.size() >= 2 && dt > 0) {
      const Sample& p = *(it - 2);
      const TimeNs span = a.stamp_ns - p.stamp_ns;
      if (span > 0 && span <= max_gap) {
        const double rate = wrap_angle(a.heading_rad - p.heading_rad) / static_cast<double>(span);
        return wrap_angle(a.heading_rad + rate * static_cast<double>(dt));
      }
    }
    return a.heading_rad;
  }
  const Sample& b = *it;
  const TimeNs span = b.stamp_ns - a.stamp_ns;
  if (span > max_gap) {
    // Too far apart to interpolate: hold the nearer end if it is close enough.
    const TimeNs da = s - a.stamp_ns;
    const TimeNs db = b.stamp_ns - s;
    if (da <= db && da <= max_ex) return a.heading_rad;
    if (db < da && db <= max_ex) return b.heading_rad;
    return std::nullopt;
  }
  const double f = static_cast<double>(s - a.stamp_ns) / static_cast<double>(span);
  return wrap_angle(a.heading_rad + f * wrap_angle(b.heading_rad - a.heading_rad));
}

bool HeadingStore::is_stale(int robot_id, TimeNs now) const {
  const auto it = robots_.find(robot_id);
  if (it == robots_.end()) return true;
  return now - it->second.last_recv_ns > ms_to_ns(cfg_.stale_after_ms);
}

std::vector<int> HeadingStore::robots() const {
  std::vector<int> ids;
  ids.reserve(robots_.size());
  for (const auto& [id, r] : robots_) {
    if (!r.history.empty()) ids.push_back(id);
  }
  return ids;
}

std::optional<TimeNs> HeadingStore::offset_estimate_ns(int robot_id) const {
  const auto it = robots_.find(robot_id);
  if (it == robots_.end()) return std::nullopt;
  return it->second.clock.offset_ns();
}

std::optional<TimeNs> HeadingStore::last_recv_ns(int robot_id) const {
  const auto it = robots_.find(robot_id);
  if (it == robots_.end()) return std::nullopt;
  return it->second.last_recv_ns;
}

std::size_t HeadingStore::size(int robot_id) const {
  const auto it = robots_.find(robot_id);
  return it == robots_.end() ? 0 : it->second.history.size();
}

}  // namespace twinsight::net
