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
  return out + buf + format_heading_streams(s.heading_streams);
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
  return out + "]}";
}

}  // namespace twinsight::daemon
