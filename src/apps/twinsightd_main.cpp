// twinsightd: the real-time daemon. All logic lives in the daemon component.
#include "twinsight/daemon/main.hpp"

int main(int argc, char** argv) { return twinsight::daemon::daemon_main(argc, argv); }
