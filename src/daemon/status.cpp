#include "twinsight/daemon/status.hpp"

#include <cstdio>

namespace twinsight::daemon {
namespace {
double rate(std::uint64_t n, double s) { return s > 0.0 ? static_cast<double>(n) / s : 0.0; }
}  // namespace

std::string format_status(const StatusSample& s) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "status: src=%s state=%s fps_in=%.1f fps_out=%.1f drops=%llu (total %llu) "
                "src_gaps=%llu src_failures=%llu ms[total=%.2f",
                s.source.c_str(), s.capture_state.c_str(), rate(s.frames_in, s.period_s),
                rate(s.frames_out, s.period_s), static_cast<unsigned long long>(s.drops),
                static_cast<unsigned long long>(s.drops_total),
                static_cast<unsigned long long>(s.src_gaps_total),
                static_cast<unsigned long long>(s.source_failures_total), s.total_ms);
  std::string out = buf;
  for (const auto& [name, ms] : s.stage_ms) {
    std::snprintf(buf, sizeof buf, " %s=%.2f", name.c_str(), ms);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "] packets in/out/bad=%llu/%llu/%llu cfg=%llu",
                static_cast<unsigned long long>(s.packets_in),
                static_cast<unsigned long long>(s.packets_out),
                static_cast<unsigned long long>(s.packets_bad),
                static_cast<unsigned long long>(s.config_generation));
  out += buf;
  for (const auto& [name, l] : {std::pair{"latency_ms", &s.latency},
                                std::pair{"latency_total_ms", &s.latency_total}}) {
    std::snprintf(buf, sizeof buf, " %s[p50=%.2f p99=%.2f max=%.2f n=%llu]", name, l->p50_ms,
                  l->p99_ms, l->max_ms, static_cast<unsigned long long>(l->count));
    out += buf;
  }
  std::snprintf(buf, sizeof buf, " faults[reopens=%llu unknown_sender=%llu send_errors=%llu]",
                static_cast<unsigned long long>(s.source_reopens_total),
                static_cast<unsigned long long>(s.unknown_senders_total),
                static_cast<unsigned long long>(s.send_errors_total));
  return out + buf;
}

std::string format_systemd_status(const StatusSample& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %.1f fps in, %.1f fps out, %llu drops, %.1f ms/frame",
                s.capture_state.c_str(), rate(s.frames_in, s.period_s),
                rate(s.frames_out, s.period_s), static_cast<unsigned long long>(s.drops_total),
                s.total_ms);
  return buf;
}

}  // namespace twinsight::daemon
