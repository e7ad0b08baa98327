// `twinsight listen`: prints the pose packets heard on the multicast group. The subcommand
// (src/tools/cmd_listen.cpp) fills ListenOptions from its CLI11 command line and calls
// run_listen(), so the listener is tested in pose_tests. Runs its own io_context on the
// calling thread.
#pragma once
#include <cstdio>
#include <functional>
#include <string>

namespace twinsight::pose {

struct ListenOptions {
  std::string group = "239.255.43.21";
  int port = 17010;
  std::string interface_address = "127.0.0.1";
  std::string key_file;    ///< Required.
  long count = 0;          ///< Exit after this many accepted packets; 0 = no limit.
  double timeout_s = 0.0;  ///< Exit after this long; 0 = no limit.
  bool json = false;       ///< JSON lines (one per packet) instead of one text line per robot.
};

/// Runs the listener; prints packets to `out`, the final counts ("listen: accepted=...") and
/// errors to `err`. `on_ready` (may be empty) runs once the group is joined, on this thread.
/// `handle_signals`: SIGINT/SIGTERM end the run cleanly (exit code 0).
/// Returns 0 after `count` packets or the timeout, 1 on a start-up error (bad key file, bad
/// address, socket failure).
int run_listen(const ListenOptions& options, std::FILE* out, std::FILE* err,
               bool handle_signals = false, const std::function<void()>& on_ready = {});

}  // namespace twinsight::pose
