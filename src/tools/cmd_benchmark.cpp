// `twinsight benchmark`: the benchmark suite (eval/benchmark.hpp): renders the
// randomized evaluation scenarios and the named eval scenarios into a cache,
// scores them with the chain of one config, prints and writes the report.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <string>

#include "twinsight/daemon/app_config.hpp"
#include "twinsight/eval/benchmark.hpp"
#include "twinsight/eval/benchmark_report.hpp"
#include "twinsight/plot/png.hpp"
#include "twinsight/tools/args.hpp"
#include "twinsight/tools/chain_config.hpp"

namespace twinsight::tools {
namespace {

void benchmark_usage(std::FILE* out) {
  std::fprintf(
      out,
      "usage: twinsight benchmark [--config FILE] [--cache DIR] [--out DIR] [--random N]\n"
      "                           [--no-named] [--jobs N] [--frames N] [--keep-images] [--json]\n"
      "                           [--seed-range eval|dev]\n"
      "Renders (once; later runs read the cache) and scores the benchmark suite:\n"
      "N randomized scenarios drawn with the evaluation seeds 900001.. (docs/evaluation.md)\n"
      "and every named eval scenario of config/scenarios/ at seed 900000. Prints the pooled\n"
      "figures, the worst scenario, every scenario and breakdowns by camera height, light\n"
      "level, robot count and distance; writes OUT/benchmark.{md,json,png}.\n"
      "  --config FILE  twinsight YAML for the chain (default: the embedded default config,\n"
      "                 i.e. config/twinsight.yaml); identifier.robot_ids is each sequence's team\n"
      "  --cache DIR    render cache (default $TWINSIGHT_CACHE or ~/.cache/twinsight/benchmark)\n"
      "  --out DIR      report folder (default CACHE/report)\n"
      "  --random N     randomized scenarios (default 30)\n"
      "  --seed-range R eval (default: seeds 900001.., the report) or dev (200001..: for tuning)\n"
      "  --no-named     leave out the named eval scenarios\n"
      "  --jobs N       scenarios rendered and scored at once (default 2)\n"
      "  --frames N     score the first N frames of each (a smoke test; figures not comparable)\n"
      "  --keep-images  also keep every frame as PNG in the cache (else each frame is rendered\n"
      "                 again while it is scored: same pixels, less time than decoding a PNG)\n"
      "  --json         print the report's JSON instead of markdown\n");
}

std::string default_cache() {
  if (const char* c = std::getenv("TWINSIGHT_CACHE"); c != nullptr && *c != '\0') {
    return std::string(c) + "/benchmark";
  }
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr ? home : "/tmp") + "/.cache/twinsight/benchmark";
}

}  // namespace

int cmd_benchmark(int argc, char** argv) {
  std::string config_path, cache, out;
  int random = 30, jobs = 2, frames = -1;
  bool named = true, json = false, keep_images = false;
  eval::SeedRange range = eval::SeedRange::kEvaluation;
  const CommandInfo command{"twinsight benchmark", benchmark_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--config")) {
      config_path = a.value();
    } else if (a.is("--cache")) {
      cache = a.value();
    } else if (a.is("--out")) {
      out = a.value();
    } else if (a.is("--random")) {
      random = a.integer<int>(0, 99999);
    } else if (a.is("--seed-range")) {
      const std::string v = a.value();
      if (v != "eval" && v != "dev") a.bad_value(v, "eval or dev");
      range = v == "dev" ? eval::SeedRange::kDevelopment : eval::SeedRange::kEvaluation;
    } else if (a.is("--no-named")) {
      named = false;
    } else if (a.is("--jobs")) {
      jobs = a.integer<int>(1, 64);
    } else if (a.is("--frames")) {
      frames = a.integer<int>(1, 1000000);
    } else if (a.is("--keep-images")) {
      keep_images = true;
    } else if (a.is("--json")) {
      json = true;
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  cv::setNumThreads(0);  // one core per job
  try {
    const ChainConfig chain =
        config_path.empty()
            ? load_chain_config_string(daemon::embedded_default_config(), "embedded default config")
            : load_chain_config(config_path);
    eval::BenchmarkOptions opt;
    opt.cache_dir = cache.empty() ? default_cache() : cache;
    opt.jobs = jobs;
    opt.max_frames = frames;
    opt.keep_images = keep_images;
    opt.on_result = [](const eval::ScenarioResult& r) {
      std::fprintf(stderr, "benchmark: %s %s: detection %.1f %%, identification %.1f %%\n",
                   r.entry.name.c_str(), r.rendered ? "rendered and scored" : "scored (cached)",
                   100 * r.table.detection_rate(), 100 * r.table.id_rate());
    };
    const auto suite = eval::benchmark_suite(random, named, range);
    const eval::BenchmarkReport report =
        eval::make_report(eval::run_benchmark(suite, chain.processor, chain.heading_store, opt));
    const std::string out_dir = out.empty() ? opt.cache_dir + "/report" : out;
    std::filesystem::create_directories(out_dir);
    const std::string md = eval::format_report_markdown(report);
    const std::string js = eval::format_report_json(report);
    std::ofstream(out_dir + "/benchmark.md") << md;
    std::ofstream(out_dir + "/benchmark.json") << js << "\n";
    const Status st = plot::save_png(eval::render_report_png(report), out_dir + "/benchmark.png");
    if (!st.is_ok()) throw std::runtime_error(st.message);
    std::printf("%s\n", json ? js.c_str() : md.c_str());
    std::fprintf(stderr, "wrote %s/benchmark.{md,json,png}\n", out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight benchmark: %s\n", e.what());
    return 2;
  }
}

}  // namespace twinsight::tools
