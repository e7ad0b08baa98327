// twinsight: the offline and operator tools, as subcommands.
#include "twinsight/tools/main.hpp"

int main(int argc, char** argv) { return twinsight::tools::tools_main(argc, argv); }
