#include "twinsight/daemon/status.hpp"

#include <cstdio>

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

std::string format_status_json(const StatusSample& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "{\"kind\":\"%s\",\"period_s\":%.3f,\"fps_in\":%.2f,\"fps_out\":%.2f,"
                "\"drops\":%llu,\"drops_total\":%llu,\"config_generation\":%llu,"
                "\"packets\":{\"in\":%llu,\"out\":%llu,\"bad\":%llu,\"unknown\":%llu},",
                s.kind == StatusKind::kFinal ? "final" : "periodic", s.period_s,
                rate(s.frames_in, s.period_s), rate(s.frames_out, s.period_s), ull(s.drops),
                ull(s.drops_total), ull(s.config_generation), ull(s.packets_in), ull(s.packets_out),
                ull(s.packets_bad), ull(s.packets_unknown));
  std::string out = buf;
  out += "\"heading_streams\":[";
  for (std::size_t i = 0; i < s.heading_streams.size(); ++i) {
    const net::HeadingStream& h = s.heading_streams[i];
    std::snprintf(buf, sizeof buf,
                  "%s{\"robot_id\":%d,\"state\":\"%s\",\"rate_hz\":%.2f,\"age_ms\":%.1f,"
                  "\"headings\":%llu}",
                  i ? "," : "", h.robot_id, net::to_string(h.state), h.rate_hz, h.age_ms,
                  ull(h.headings));
    out += buf;
  }
  out += "],\"robots\":[";
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSeen& r = s.robots[i];
    char age[32] = "null";
    if (r.seen_age_ms) std::snprintf(age, sizeof age, "%.1f", *r.seen_age_ms);
    std::snprintf(buf, sizeof buf,
                  "%s{\"robot_id\":%d,\"state\":\"%s\",\"seen_age_ms\":%s,\"x_m\":%.3f,"
                  "\"y_m\":%.3f}",
                  i ? "," : "", r.robot_id, ident::to_string(r.state), age, r.x_m, r.y_m);
    out += buf;
  }
  out += "],\"observer\":{\"mode\":\"";
  const ObserverStatus& o = s.observer;
  out += o.mode == ObserverStatus::Mode::kStatic ? "static\"" : "state\"";
  for (std::size_t i = 0; i < net::kObserverInputs; ++i) {
    std::snprintf(buf, sizeof buf,
                  ",\"%s\":{\"status\":\"%s\",\"stale_frames\":%llu,\"missing_frames\":%llu,"
                  "\"samples\":%llu}",
                  net::to_string(static_cast<net::ObserverInput>(i)), net::to_string(o.last[i]),
                  ull(o.stale_frames[i]), ull(o.missing_frames[i]), ull(o.samples[i]));
    out += buf;
  }
  std::snprintf(buf, sizeof buf,
                ",\"frames\":%llu,\"datagrams\":%llu,\"bad\":%llu,\"unknown_sender\":%llu}}",
                ull(o.frames), ull(o.datagrams), ull(o.bad), ull(o.unknown_sender));
  return out + buf;
}

}  // namespace twinsight::daemon
