// twinsight plot-soak: PNG plots of a soak run's CSVs (see plot/soak.hpp).
#include <cstdio>
#include <exception>
#include <string>

#include "twinsight/plot/soak.hpp"

namespace twinsight::tools {
namespace {
void usage() {
  std::fprintf(stderr,
               "usage: twinsight plot-soak --dir DIR\n"
               "Reads DIR/soak.csv (header %s)\n"
               "and DIR/latency_hist.csv (header %s), written by scripts/soak,\n"
               "and writes DIR/fps.png, DIR/rss.png, DIR/latency_hist.png and\n"
               "DIR/latency_over_time.png. Exit 0, or 2 with file, line and column of a bad CSV.\n",
               plot::kSoakHeader, plot::kLatencyHistHeader);
}
}  // namespace

int cmd_plot_soak(int argc, char** argv) {
  std::string dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else {
      std::fprintf(stderr, "twinsight plot-soak: unknown or incomplete argument '%s'\n", a.c_str());
      usage();
      return 2;
    }
  }
  if (dir.empty()) {
    usage();
    return 2;
  }
  try {
    plot::SoakPlots plots;
    const Status st = plot::write_soak_plots(dir, plots);
    if (!st.is_ok()) {
      std::fprintf(stderr, "twinsight plot-soak: %s\n", st.message.c_str());
      return 2;
    }
    for (const auto& p : plots.written) std::printf("wrote %s\n", p.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight plot-soak: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace twinsight::tools
