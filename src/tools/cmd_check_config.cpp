// twinsight check-config FILE...: validates daemon config files, as
// `twinsightd --check-config` does. Exit 0: all valid; 2: any invalid.
// --print-reference writes the reference config/twinsight.yaml to stdout.
#include <cstdio>
#include <string>
#include <vector>

#include "twinsight/daemon/app_config.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {

int cmd_check_config(int argc, char** argv) {
  Command app{
      "Validates each twinsightd config file (unknown keys, types, ranges).\n"
      "Prints 'FILE: OK' or the error naming file, key path, value and what\n"
      "was expected. Exit 0 when all are valid, 2 otherwise.",
      "twinsight check-config"};
  std::vector<std::string> files;
  bool print_reference = false;
  app.add_option("FILE", files, "twinsightd config files");
  app.add_flag("--print-reference", print_reference,
               "write the reference config/twinsight.yaml to stdout (every key at its default, "
               "generated from the config schema) and exit");
  if (const auto rc = app.read(argc, argv, [&]() -> std::string {
        return print_reference || !files.empty() ? "" : "FILE is required";
      })) {
    return *rc;
  }
  if (print_reference) {
    std::fputs(daemon::reference_config_text().c_str(), stdout);
    return 0;
  }
  int rc = 0;
  for (const std::string& file : files) {
    const std::string err = daemon::check_config_file(file);
    if (err.empty()) {
      std::printf("%s: OK\n", file.c_str());
    } else {
      std::fprintf(stderr, "%s\n", err.c_str());
      rc = 2;
    }
  }
  return rc;
}

}  // namespace twinsight::tools
