// twinsight plot-soak: PNG plots of a soak run's CSVs (see plot/soak.hpp).
#include <cstdio>
#include <string>

#include "twinsight/plot/soak.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {

int cmd_plot_soak(int argc, char** argv) {
  Command app{"Reads DIR/soak.csv (header " + std::string(plot::kSoakHeader) +
                   ")\nand DIR/latency_hist.csv (header " + plot::kLatencyHistHeader +
                   "), written by scripts/soak,\n"
                   "and writes DIR/fps.png, DIR/rss.png, DIR/latency_hist.png and\n"
                   "DIR/latency_over_time.png. Exit 0, or 2 with file, line and column of a bad CSV.",
               "twinsight plot-soak"};
  std::string dir;
  app.add_option("--dir", dir, "soak run folder")->required()->type_name("DIR");
  if (const auto rc = app.read(argc, argv)) return *rc;
  return app.run(2, [&] {
    plot::SoakPlots plots;
    const Status st = plot::write_soak_plots(dir, plots);
    if (!st.is_ok()) {
      std::fprintf(stderr, "twinsight plot-soak: %s\n", st.message.c_str());
      return 2;
    }
    for (const auto& p : plots.written) std::printf("wrote %s\n", p.c_str());
    return 0;
  });
}

}  // namespace twinsight::tools
