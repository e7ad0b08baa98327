// twinsight plot-soak: PNG plots of a soak run's CSVs (see plot/soak.hpp).
#include <cstdio>
#include <exception>
#include <string>

#include "twinsight/plot/soak.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {
void usage(std::FILE* out) {
  std::fprintf(out,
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
  const CommandInfo command{"twinsight plot-soak", usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (!a.is("--dir")) return false;
    dir = a.value();
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  if (dir.empty()) return usage_error(command, "--dir DIR is required");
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
