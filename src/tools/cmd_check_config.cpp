// twinsight check-config FILE...: validates daemon config files, as
// `twinsightd --check-config` does. Exit 0: all valid; 2: any invalid.
// --print-reference writes the reference config/twinsight.yaml to stdout.
#include <cstdio>
#include <string>

#include "twinsight/daemon/app_config.hpp"

namespace twinsight::tools {

int cmd_check_config(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--print-reference") {
    std::fputs(daemon::reference_config_text().c_str(), stdout);
    return 0;
  }
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: twinsight check-config FILE...  |  --print-reference\n"
                 "Validates each twinsightd config file (unknown keys, types, ranges).\n"
                 "Prints 'FILE: OK' or the error naming file, key path, value and what\n"
                 "was expected. Exit 0 when all are valid, 2 otherwise.\n"
                 "--print-reference: the reference config/twinsight.yaml (every key at its\n"
                 "default, generated from the config schema).\n");
    return argc < 2 ? 2 : 0;
  }
  int rc = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string err = daemon::check_config_file(argv[i]);
    if (err.empty()) {
      std::printf("%s: OK\n", argv[i]);
    } else {
      std::fprintf(stderr, "%s\n", err.c_str());
      rc = 2;
    }
  }
  return rc;
}

}  // namespace twinsight::tools
