// `twinsight flood`: sends NimbRo heading datagrams at a fixed rate (default 10,000 per
// second) to a daemon's heading port, for reliability tests (see net/flood.hpp and
// scripts/flood_bench).
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <string>

#include "twinsight/net/flood.hpp"
#include "twinsight/tools/args.hpp"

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

void flood_usage(std::FILE* out) { std::fputs(kFloodUsage, out); }

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

int cmd_flood(int argc, char** argv) {
  net::FloodOptions o;
  const ArgsRead read = read_args(argc, argv, {"flood", flood_usage}, [&](ArgReader& a) {
    if (a.is("--to")) {
      o.to_address = a.value();
    } else if (a.is("--from")) {
      o.from_address = a.value();
    } else if (a.is("--port")) {
      o.to_port = a.integer(1, 65535);
    } else if (a.is("--from-port")) {
      o.from_port = a.integer(0, 65535);
    } else if (a.is("--rate-hz")) {
      o.rate_hz = a.real(1e-3, 1e7);
    } else if (a.is("--duration-s")) {
      o.duration_s = a.real(0, 1e6);
    } else if (a.is("--count")) {
      o.count = a.integer<std::uint64_t>(0, 1'000'000'000'000);
    } else if (a.is("--heading-rad")) {
      o.heading_rad = a.real(-7, 7);
    } else if (a.is("--stamp-offset-s")) {
      o.stamp_offset_s = a.real(-1e6, 1e6);
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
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
