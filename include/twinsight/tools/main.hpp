// Entry point of the `twinsight` tools executable: dispatches subcommands.
#pragma once

namespace twinsight::tools {
/// Runs `twinsight <subcommand> [args...]`; returns the process exit code.
int tools_main(int argc, char** argv);
}  // namespace twinsight::tools
