#include "twinsight/daemon/status.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "twinsight/core/decimal.hpp"

namespace twinsight::daemon {
namespace {
double rate(std::uint64_t n, double s) { return s > 0.0 ? static_cast<double>(n) / s : 0.0; }
unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

std::string prefix(const StatusSample& s) {
  if (s.kind == StatusKind::kPeriodic) return "status: ";
  char buf[64];
  std::snprintf(buf, sizeof buf, "final status (%.1f s): ", s.period_s);
  return buf;
}
}  // namespace

std::string format_heading_streams(const std::vector<net::HeadingStream>& streams) {
  if (streams.empty()) return {};
  std::string out = " headings[";
  std::string stale;
  char buf[96];
  for (std::size_t i = 0; i < streams.size(); ++i) {
    const net::HeadingStream& h = streams[i];
    if (h.state == net::StreamState::kNeverHeard) {
      std::snprintf(buf, sizeof buf, "%s%d=never", i ? " " : "", h.robot_id);
    } else {
      std::snprintf(buf, sizeof buf, "%s%d=%.1fHz,%.0fms", i ? " " : "", h.robot_id, h.rate_hz,
                    h.age_ms);
    }
    out += buf;
    if (h.state == net::StreamState::kFresh) continue;
    if (!stale.empty()) stale += ' ';
    stale += std::to_string(h.robot_id);
    if (h.state == net::StreamState::kNeverHeard) stale += "(never)";
  }
  return out + "] stale=" + (stale.empty() ? std::string("none") : "[" + stale + "]");
}

std::string format_observer_status(const ObserverStatus& o) {
  if (o.mode == ObserverStatus::Mode::kStatic) return {};
  std::string out = " observer[";
  for (std::size_t i = 0; i < net::kObserverInputs; ++i) {
    if (i > 0) out += ' ';
    out += net::to_string(static_cast<net::ObserverInput>(i));
    out += '=';
    out += net::to_string(o.last[i]);
  }
  const auto append_list = [&out](const char* name,
                                  const std::array<std::uint64_t, net::kObserverInputs>& a) {
    out += name;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (i > 0) out += '/';
      out += std::to_string(a[i]);
    }
  };
  append_list(" stale_frames=", o.stale_frames);
  append_list(" missing_frames=", o.missing_frames);
  char buf[160];
  std::snprintf(buf, sizeof buf, " frames=%llu datagrams=%llu bad=%llu unknown=%llu]",
                ull(o.frames), ull(o.datagrams), ull(o.bad), ull(o.unknown_sender));
  return out + buf;
}

std::string format_status(const StatusSample& s) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "src=%s state=%s fps_in=%.1f fps_out=%.1f drops=%llu (total %llu) "
                "src_gaps=%llu src_failures=%llu ms[total=%.2f",
                s.source.c_str(), s.capture_state.c_str(), rate(s.frames_in, s.period_s),
                rate(s.frames_out, s.period_s), ull(s.drops), ull(s.drops_total),
                ull(s.src_gaps_total), ull(s.source_failures_total), s.total_ms);
  std::string out = prefix(s) + buf;
  for (const auto& [name, ms] : s.stage_ms) {
    std::snprintf(buf, sizeof buf, " %s=%.2f", name.c_str(), ms);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "] packets in/out/bad/unknown=%llu/%llu/%llu/%llu cfg=%llu",
                ull(s.packets_in), ull(s.packets_out), ull(s.packets_bad), ull(s.packets_unknown),
                ull(s.config_generation));
  out += buf;
  for (const auto& [name, l] : {std::pair{"latency_ms", &s.latency},
                                std::pair{"latency_total_ms", &s.latency_total}}) {
    std::snprintf(buf, sizeof buf, " %s[p50=%.2f p99=%.2f max=%.2f n=%llu]", name, l->p50_ms,
                  l->p99_ms, l->max_ms, ull(l->count));
    out += buf;
  }
  std::snprintf(buf, sizeof buf, " faults[reopens=%llu unknown_sender=%llu send_errors=%llu]",
                ull(s.source_reopens_total), ull(s.unknown_senders_total),
                ull(s.send_errors_total));
  return out + buf + format_heading_streams(s.heading_streams) + format_observer_status(s.observer);
}

std::string format_systemd_status(const StatusSample& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %.1f fps in, %.1f fps out, %llu drops, %.1f ms/frame",
                s.capture_state.c_str(), rate(s.frames_in, s.period_s),
                rate(s.frames_out, s.period_s), ull(s.drops_total), s.total_ms);
  std::string out = buf;
  std::size_t stale = 0;
  for (const net::HeadingStream& h : s.heading_streams) {
    if (h.state != net::StreamState::kFresh) ++stale;
  }
  if (stale > 0) out += ", " + std::to_string(stale) + " heading streams stale";
  if (s.observer.mode == ObserverStatus::Mode::kState &&
      s.observer.last[static_cast<std::size_t>(net::ObserverInput::kHeadJoints)] !=
          net::InputStatus::kFresh) {
    out += ", static camera (head joints not fresh)";
  }
  return out;
}

namespace {

using Json = nlohmann::ordered_json;

Json heading_stream_json(const net::HeadingStream& h) {
  return Json{{"robot_id", h.robot_id},
              {"state", net::to_string(h.state)},
              {"rate_hz", round_decimals(h.rate_hz, 2)},
              {"age_ms", round_decimals(h.age_ms, 1)},
              {"headings", h.headings}};
}

Json robot_json(const RobotSeen& r) {
  return Json{{"robot_id", r.robot_id},
              {"state", ident::to_string(r.state)},
              {"seen_age_ms", r.seen_age_ms ? Json(round_decimals(*r.seen_age_ms, 1)) : Json()},
              {"x_m", round_decimals(r.x_m, 3)},
              {"y_m", round_decimals(r.y_m, 3)}};
}

Json observer_json(const ObserverStatus& o) {
  Json j{{"mode", o.mode == ObserverStatus::Mode::kStatic ? "static" : "state"}};
  for (std::size_t i = 0; i < net::kObserverInputs; ++i) {
    j[net::to_string(static_cast<net::ObserverInput>(i))] =
        Json{{"status", net::to_string(o.last[i])},
             {"stale_frames", o.stale_frames[i]},
             {"missing_frames", o.missing_frames[i]},
             {"samples", o.samples[i]}};
  }
  j["frames"] = o.frames;
  j["datagrams"] = o.datagrams;
  j["bad"] = o.bad;
  j["unknown_sender"] = o.unknown_sender;
  return j;
}

}  // namespace

std::string format_status_json(const StatusSample& s) {
  Json j;
  j["kind"] = s.kind == StatusKind::kFinal ? "final" : "periodic";
  j["period_s"] = round_decimals(s.period_s, 3);
  j["fps_in"] = round_decimals(rate(s.frames_in, s.period_s), 2);
  j["fps_out"] = round_decimals(rate(s.frames_out, s.period_s), 2);
  j["drops"] = s.drops;
  j["drops_total"] = s.drops_total;
  j["config_generation"] = s.config_generation;
  j["packets"] = Json{{"in", s.packets_in},
                      {"out", s.packets_out},
                      {"bad", s.packets_bad},
                      {"unknown", s.packets_unknown}};
  Json& streams = j["heading_streams"] = Json::array();
  for (const net::HeadingStream& h : s.heading_streams) streams.push_back(heading_stream_json(h));
  Json& robots = j["robots"] = Json::array();
  for (const RobotSeen& r : s.robots) robots.push_back(robot_json(r));
  j["observer"] = observer_json(s.observer);
  return j.dump();
}

}  // namespace twinsight::daemon
