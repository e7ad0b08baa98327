// `twinsight listen`: prints the fused-pose packets heard on the multicast group
// (include/twinsight/pose/listen.hpp runs it).
#include <cstdio>
#include <string>

#include "twinsight/pose/listen.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

void add_listen_options(CLI::App& app, pose::ListenOptions& o) {
  app.add_option("--key", o.key_file, "team key file (hex or raw, >= 16 bytes, mode 0600)")
      ->required()
      ->type_name("FILE");
  app.add_option("--group", o.group, "multicast group")->type_name("G");
  app.add_option("--port", o.port, "UDP port")->check(CLI::Range(1, 65535));
  app.add_option("--interface", o.interface_address,
                 "join on the interface with this IPv4 address ('' = chosen by the system)")
      ->type_name("ADDR");
  app.add_option("--count", o.count, "exit after N accepted packets (0: no limit)")
      ->check(CLI::Range(0L, 1L << 40));
  app.add_option("--timeout-s", o.timeout_s, "exit after S seconds (0: no limit)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_flag("--json", o.json, "one JSON object per packet instead of one text line per robot");
}

}  // namespace

int cmd_listen(int argc, char** argv) {
  Command app{
      "Prints the fused-pose packets multicast by twinsight daemons (docs/pose_packet.md).\n"
      "Only packets with a valid MAC under the team key and a fresh sequence number are shown;\n"
      "rejects are counted by reason and reported at the end (stderr).\n"
      "Exits 0 after N packets, the timeout or SIGINT; 1 on a start-up error; 2 on bad usage.",
      "twinsight listen"};
  pose::ListenOptions options;
  add_listen_options(app, options);
  if (const auto rc = app.read(argc, argv)) return *rc;
  return pose::run_listen(options, stdout, stderr, /*handle_signals=*/true);
}

}  // namespace twinsight::tools
