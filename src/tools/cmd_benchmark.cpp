// `twinsight benchmark`: the benchmark suite (eval/benchmark.hpp): renders the
// randomized evaluation scenarios and the named eval scenarios into a cache,
// scores them with the chain of one config, prints and writes the report.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <string>

#include "twinsight/daemon/app_config.hpp"
#include "twinsight/eval/benchmark.hpp"
#include "twinsight/eval/benchmark_report.hpp"
#include "twinsight/plot/png.hpp"
#include "twinsight/tools/chain_config.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

struct BenchmarkArgs {
  std::string config_path, cache, out;
  int random = 30;
  int jobs = 2;
  int frames = -1;
  bool no_named = false;
  bool json = false;
  bool keep_images = false;
  std::string seed_range = "eval";
};

std::string default_cache() {
  if (const char* c = std::getenv("TWINSIGHT_CACHE"); c != nullptr && *c != '\0') {
    return std::string(c) + "/benchmark";
  }
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr ? home : "/tmp") + "/.cache/twinsight/benchmark";
}

void add_benchmark_options(CLI::App& app, BenchmarkArgs& a) {
  add_config_option(app, a.config_path,
                    "the chain (default: the embedded default config, i.e. "
                    "config/twinsight.yaml); identifier.robot_ids is each sequence's team");
  app.add_option("--cache", a.cache,
                 "render cache (default $TWINSIGHT_CACHE or ~/.cache/twinsight/benchmark)")
      ->type_name("DIR");
  app.add_option("--out", a.out, "report folder (default CACHE/report)")->type_name("DIR");
  app.add_option("--random", a.random, "randomized scenarios")->check(CLI::Range(0, 99999));
  app.add_option("--seed-range", a.seed_range,
                 "eval (seeds 900001..: the report) or dev (200001..: for tuning)")
      ->check(CLI::IsMember({"eval", "dev"}));
  app.add_flag("--no-named", a.no_named, "leave out the named eval scenarios");
  app.add_option("--jobs", a.jobs, "scenarios rendered and scored at once")
      ->check(CLI::Range(1, 64));
  app.add_option("--frames", a.frames,
                 "score the first N frames of each (a smoke test; figures not comparable; "
                 "-1: all)")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--keep-images", a.keep_images,
               "also keep every frame as PNG in the cache (else each frame is rendered again "
               "while it is scored: same pixels, less time than decoding a PNG)");
  app.add_flag("--json", a.json, "print the report's JSON instead of markdown");
}

ChainConfig benchmark_chain(const std::string& config_path) {
  return config_path.empty() ? load_chain_config_string(daemon::embedded_default_config(),
                                                        "embedded default config")
                             : load_chain_config(config_path);
}

/// OUT/benchmark.{md,json,png}; prints the markdown or the JSON.
void write_report(const BenchmarkArgs& a, const std::string& out_dir,
                  const eval::BenchmarkReport& report) {
  std::filesystem::create_directories(out_dir);
  const std::string md = eval::format_report_markdown(report);
  const std::string js = eval::format_report_json(report);
  std::ofstream(out_dir + "/benchmark.md") << md;
  std::ofstream(out_dir + "/benchmark.json") << js << "\n";
  const Status st = plot::save_png(eval::render_report_png(report), out_dir + "/benchmark.png");
  if (!st.is_ok()) throw std::runtime_error(st.message);
  std::printf("%s\n", a.json ? js.c_str() : md.c_str());
  std::fprintf(stderr, "wrote %s/benchmark.{md,json,png}\n", out_dir.c_str());
}

int run_benchmark(const BenchmarkArgs& a) {
  const ChainConfig chain = benchmark_chain(a.config_path);
  eval::BenchmarkOptions opt;
  opt.cache_dir = a.cache.empty() ? default_cache() : a.cache;
  opt.jobs = a.jobs;
  opt.max_frames = a.frames;
  opt.keep_images = a.keep_images;
  opt.on_result = [](const eval::ScenarioResult& r) {
    std::fprintf(stderr, "benchmark: %s %s: detection %.1f %%, identification %.1f %%\n",
                 r.entry.name.c_str(), r.rendered ? "rendered and scored" : "scored (cached)",
                 100 * r.table.detection_rate(), 100 * r.table.id_rate());
  };
  const eval::SeedRange range =
      a.seed_range == "dev" ? eval::SeedRange::kDevelopment : eval::SeedRange::kEvaluation;
  const auto suite = eval::benchmark_suite(a.random, !a.no_named, range);
  const eval::BenchmarkReport report =
      eval::make_report(eval::run_benchmark(suite, chain.processor, chain.heading_store, opt));
  write_report(a, a.out.empty() ? opt.cache_dir + "/report" : a.out, report);
  return 0;
}

}  // namespace

int cmd_benchmark(int argc, char** argv) {
  Command app{
      "Renders (once; later runs read the cache) and scores the benchmark suite:\n"
      "N randomized scenarios drawn with the evaluation seeds 900001.. (docs/evaluation.md)\n"
      "and every named eval scenario of config/scenarios/ at seed 900000. Prints the pooled\n"
      "figures, the worst scenario, every scenario and breakdowns by camera height, light\n"
      "level, robot count and distance; writes OUT/benchmark.{md,json,png}.",
      "twinsight benchmark"};
  BenchmarkArgs a;
  add_benchmark_options(app, a);
  if (const auto rc = app.read(argc, argv)) return *rc;
  cv::setNumThreads(0);  // one core per job
  return app.run(2, [&] { return run_benchmark(a); });
}

}  // namespace twinsight::tools
