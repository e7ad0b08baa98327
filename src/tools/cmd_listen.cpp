// `twinsight listen`: see include/twinsight/pose/listen.hpp.
#include <cstdio>
#include <string>

#include "twinsight/pose/listen.hpp"

namespace twinsight::tools {

int cmd_listen(int argc, char** argv) {
  pose::ListenOptions options;
  const std::string error = pose::parse_listen_args(argc, argv, options);
  if (!error.empty()) {
    std::fprintf(stderr, "listen: %s\n\n%s", error.c_str(), pose::kListenUsage);
    return 2;
  }
  if (options.help) {
    std::fputs(pose::kListenUsage, stdout);
    return 0;
  }
  return pose::run_listen(options, stdout, stderr, /*handle_signals=*/true);
}

}  // namespace twinsight::tools
