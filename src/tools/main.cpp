#include "twinsight/tools/main.hpp"

#include <cstdio>
#include <cstring>
#include <string_view>

namespace twinsight::tools {

#define TWINSIGHT_COMMAND(name, function, help) int function(int argc, char** argv);
#include "twinsight/tools/commands.def"
#undef TWINSIGHT_COMMAND

namespace {
struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* help;
};

const Command kCommands[] = {
#define TWINSIGHT_COMMAND(name, function, help) {#name, function, help},
#include "twinsight/tools/commands.def"
#undef TWINSIGHT_COMMAND
    {nullptr, nullptr, nullptr},
};

void usage(std::FILE* out) {
  std::fprintf(out, "usage: twinsight <command> [args...]\n\ncommands:\n");
  for (const Command* c = kCommands; c->name != nullptr; ++c) {
    std::fprintf(out, "  %-16s %s\n", c->name, c->help);
  }
  std::fprintf(out, "\n'twinsight <command> --help' describes each command.\n");
}
}  // namespace

int tools_main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string_view cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  for (const Command* c = kCommands; c->name != nullptr; ++c) {
    if (cmd == c->name) return c->run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "twinsight: unknown command '%s'\n\n", argv[1]);
  usage(stderr);
  return 2;
}

}  // namespace twinsight::tools
