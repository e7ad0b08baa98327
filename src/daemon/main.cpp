#include "twinsight/daemon/main.hpp"

#include <cstdio>

namespace twinsight::daemon {
// Placeholder until the foundation work lands (issue 2): refuses to run.
int daemon_main(int /*argc*/, char** /*argv*/) {
  std::fprintf(stderr, "twinsightd: not built yet\n");
  return 2;
}
}  // namespace twinsight::daemon
