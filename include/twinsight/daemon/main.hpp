// Entry point of twinsightd.
#pragma once

namespace twinsight::daemon {
/// Runs the daemon: parses the command line, loads the config, wires the threads,
/// and blocks until SIGTERM/SIGINT. Returns the process exit code
/// (0 clean stop, 2 bad configuration or start-up failure).
int daemon_main(int argc, char** argv);
}  // namespace twinsight::daemon
