// `twinsight flood`: sends NimbRo heading datagrams at a fixed rate (default 10,000 per
// second) to a daemon's heading port, for reliability tests (see net/flood.hpp and
// scripts/flood_bench).
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <string>

#include "twinsight/net/flood.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

void add_flood_options(CLI::App& app, net::FloodOptions& o) {
  app.add_option("--to", o.to_address, "destination address")->type_name("ADDR");
  app.add_option("--port", o.to_port, "destination port, the daemon's heading_receiver.port")
      ->check(CLI::Range(1, 65535));
  app.add_option("--from", o.from_address, "local address")->type_name("ADDR");
  app.add_option("--from-port", o.from_port,
                 "local port (0 = ephemeral: an unknown sender; a configured robot's port makes "
                 "the flood come from that robot)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--rate-hz", o.rate_hz, "datagrams per second")->check(CLI::Range(1e-3, 1e7));
  app.add_option("--duration-s", o.duration_s, "stop after S seconds")->check(CLI::Range(0.0, 1e6));
  app.add_option("--count", o.count, "stop after N datagrams (0: no limit)")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1'000'000'000'000}));
  app.add_option("--heading-rad", o.heading_rad, "the heading the messages claim")
      ->check(CLI::Range(-7.0, 7.0));
  app.add_option("--stamp-offset-s", o.stamp_offset_s, "sender clock = CLOCK_MONOTONIC + X")
      ->check(CLI::Range(-1e6, 1e6));
}

}  // namespace

int cmd_flood(int argc, char** argv) {
  Command app{
      "Sends one NimbRo RobotHeading datagram after another to ADDR:P at R per second.\n"
      "Prints 'flood: sent=N errors=E elapsed_s=T rate_hz=R'. SIGINT/SIGTERM stop early.\n"
      "Exits 0, 1 when the socket cannot be bound, 2 on bad usage.",
      "twinsight flood"};
  net::FloodOptions o;
  add_flood_options(app, o);
  if (const auto rc = app.read(argc, argv)) return *rc;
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
