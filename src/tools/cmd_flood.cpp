// `twinsight flood`: sends NimbRo heading datagrams at a fixed rate (default 10,000 per
// second) to a daemon's heading port, for reliability tests (see net/flood.hpp and
// scripts/flood_bench).
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "twinsight/net/flood.hpp"

namespace twinsight::tools {
namespace {

constexpr const char* kFloodUsage =
    "usage: twinsight flood [--to ADDR] [--port P] [--from ADDR] [--from-port P]\n"
    "                       [--rate-hz R] [--duration-s S] [--count N] [--heading-rad H]\n"
    "                       [--stamp-offset-s X]\n"
    "Sends one NimbRo RobotHeading datagram after another to ADDR:P at R per second.\n"
    "  --to ADDR           destination address (default 127.0.0.1)\n"
    "  --port P            destination port, the daemon's heading_receiver.port (default 17001)\n"
    "  --from ADDR         local address (default 127.0.0.1)\n"
    "  --from-port P       local port (default 0 = ephemeral: an unknown sender; a configured\n"
    "                      robot's port makes the flood come from that robot)\n"
    "  --rate-hz R         datagrams per second (default 10000)\n"
    "  --duration-s S      stop after S seconds (default 10)\n"
    "  --count N           stop after N datagrams (default: no limit)\n"
    "  --heading-rad H     the heading the messages claim (default 1.0)\n"
    "  --stamp-offset-s X  sender clock = CLOCK_MONOTONIC + X (default 0)\n"
    "Prints 'flood: sent=N errors=E elapsed_s=T rate_hz=R'. SIGINT/SIGTERM stop early.\n"
    "Exits 0, 1 when the socket cannot be bound, 2 on bad usage.\n";

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

bool number(const char* s, double min, double max, double& out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v) || v < min || v > max) {
    return false;
  }
  out = v;
  return true;
}

}  // namespace

int cmd_flood(int argc, char** argv) {
  net::FloodOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kFloodUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "flood: unknown option or missing value '%s'\n\n%s", argv[i],
                   kFloodUsage);
      return 2;
    }
    const char* v = argv[++i];
    double d = 0.0;
    bool ok = true;
    if (a == "--to") {
      o.to_address = v;
    } else if (a == "--from") {
      o.from_address = v;
    } else if (a == "--port") {
      ok = number(v, 1, 65535, d) && d == std::floor(d);
      o.to_port = static_cast<int>(d);
    } else if (a == "--from-port") {
      ok = number(v, 0, 65535, d) && d == std::floor(d);
      o.from_port = static_cast<int>(d);
    } else if (a == "--rate-hz") {
      ok = number(v, 1e-3, 1e7, d);
      o.rate_hz = d;
    } else if (a == "--duration-s") {
      ok = number(v, 0, 1e6, d);
      o.duration_s = d;
    } else if (a == "--count") {
      ok = number(v, 0, 1e12, d) && d == std::floor(d);
      o.count = static_cast<std::uint64_t>(d);
    } else if (a == "--heading-rad") {
      ok = number(v, -7, 7, d);
      o.heading_rad = d;
    } else if (a == "--stamp-offset-s") {
      ok = number(v, -1e6, 1e6, d);
      o.stamp_offset_s = d;
    } else {
      std::fprintf(stderr, "flood: unknown option '%s'\n\n%s", argv[i - 1], kFloodUsage);
      return 2;
    }
    if (!ok) {
      std::fprintf(stderr, "flood: bad value '%s' for %s\n", v, argv[i - 1]);
      return 2;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const net::FloodResult r = net::run_flood(o, &g_stop);
  if (!r.status.is_ok()) {
    std::fprintf(stderr, "%s\n", r.status.message.c_str());
    return 1;
  }
  std::printf("flood: sent=%llu errors=%llu elapsed_s=%.3f rate_hz=%.0f\n",
              static_cast<unsigned long long>(r.sent), static_cast<unsigned long long>(r.errors),
              r.elapsed_s, r.elapsed_s > 0 ? static_cast<double>(r.sent) / r.elapsed_s : 0.0);
  return 0;
}

}  // namespace twinsight::tools
