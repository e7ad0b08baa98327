// `twinsight sim`: renders a scenario of the synthetic world into a sequence
// (docs/sequence_format.md), a contact sheet, or a render benchmark.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <memory>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "twinsight/sim/random_scenario.hpp"
#include "twinsight/sim/scenario.hpp"
#include "twinsight/sim/sequence_writer.hpp"
#include "twinsight/sim/world.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/tools/cli.hpp"

namespace twinsight::tools {
namespace {

int contact_sheet(const std::string& out, long seed_override) {
  const auto files = sim::scenario_files();
  if (files.empty()) {
    std::fprintf(stderr, "twinsight sim: no scenario files found\n");
    return 1;
  }
  const int tw = 384, th = 216, cols = 3;
  std::vector<cv::Mat> tiles;
  for (const auto& file : files) {
    sim::Scenario s = sim::load_scenario(file);
    const std::uint64_t seed =
        seed_override >= 0 ? static_cast<std::uint64_t>(seed_override) : s.seed;
    sim::World world(s, seed);
    // Sample instants at 20, 40 and 60 % of the scenario (at most 15 s in); the
    // sheet shows the one with the most robots at least half visible.
    sim::SimFrame f;
    int best = -1;
    for (const double share : {0.2, 0.4, 0.6}) {
      const int target =
          std::min({world.frame_count() - 1, static_cast<int>(world.frame_count() * share),
                    static_cast<int>(15.0 * s.fps)});
      if (target < world.frame_index()) continue;
      while (world.frame_index() < target) (void)world.skip();
      sim::SimFrame g = world.step();
      int visible = 0;
      for (const auto& r : g.robots) visible += r.visible_fraction >= 0.5 ? 1 : 0;
      if (visible > best) {
        best = visible;
        f = std::move(g);
      }
    }
    cv::Mat tile;
    cv::resize(f.bgr, tile, cv::Size(tw, th), 0, 0, cv::INTER_AREA);
    cv::putText(tile, s.name + (s.use == sim::ScenarioUse::kTrain ? " (train)" : " (eval)"),
                cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3);
    cv::putText(tile, s.name + (s.use == sim::ScenarioUse::kTrain ? " (train)" : " (eval)"),
                cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1);
    tiles.push_back(tile);
  }
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  cv::Mat sheet(rows * th, cols * tw, CV_8UC3, cv::Scalar::all(30));
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    tiles[i].copyTo(sheet(cv::Rect(c * tw, r * th, tw, th)));
  }
  if (!cv::imwrite(out, sheet, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    std::fprintf(stderr, "twinsight sim: cannot write %s\n", out.c_str());
    return 1;
  }
  std::printf("wrote %s (%zu scenarios)\n", out.c_str(), tiles.size());
  return 0;
}

struct SimArgs {
  std::string scenario, out, sheet, bench;
  long seed = -1;    ///< -1: the scenario's.
  long frames = -1;  ///< -1: all.
  long every = 1;
  cv::Size size{0, 0};  ///< 0 x 0: the scenario's.
  bool clean = false, random = false;
  std::string use = "eval";
};

void add_sim_options(CLI::App& app, SimArgs& a) {
  app.add_option("--scenario", a.scenario,
                 "scenario YAML (config/scenarios/*.yaml); a file with a random: block is a "
                 "distribution: the scenario is drawn by --seed")
      ->type_name("FILE");
  app.add_flag("--random", a.random,
               "draw the whole scenario from the documented ranges by --seed (docs/sim.md); its "
               "YAML is written as DIR/scenario.yaml");
  app.add_option("--use", a.use, "the drawn scenario's use")->check(CLI::IsMember({"train", "eval"}));
  app.add_option("--out", a.out, "sequence folder to write")->type_name("DIR");
  app.add_option("--seed", a.seed, "override the scenario's seed (-1: the scenario's)");
  app.add_option("--frames", a.frames, "render at most N frames (-1: all)");
  app.add_option("--every", a.every, "write the image of every N-th frame (CSV rows for all)")
      ->check(CLI::Range(1L, std::numeric_limits<long>::max()));
  add_size_option(app, "--size", a.size, {64, 48},
                  "render size (intrinsics scaled; default the scenario's)");
  app.add_flag("--clean", a.clean, "no noise/blur/JPEG");
  app.add_option("--contact-sheet", a.sheet, "one sample frame of every scenario in one PNG")
      ->type_name("OUT.png");
  app.add_option("--bench", a.bench, "render only; print the median ms per frame (one core)")
      ->type_name("FILE");
}

/// Empty when the inputs are one of the forms, else what is wrong.
std::string check_inputs(const SimArgs& a) {
  const std::string& file = !a.bench.empty() ? a.bench : a.scenario;
  if ((file.empty() && !a.random) || (a.bench.empty() && a.out.empty())) {
    return "give --scenario FILE --out DIR, --random --seed N --out DIR, --bench FILE "
           "or --contact-sheet";
  }
  if ((a.random || (!file.empty() && sim::is_random_scenario_file(file))) && a.seed < 0) {
    return "a randomized scenario needs --seed N";
  }
  return "";
}

sim::ScenarioSource scenario_of(const SimArgs& a) {
  if (a.random) {
    return sim::draw_random_scenario(
        {}, static_cast<std::uint64_t>(a.seed),
        a.use == "train" ? sim::ScenarioUse::kTrain : sim::ScenarioUse::kEval);
  }
  const std::string& file = !a.bench.empty() ? a.bench : a.scenario;
  return sim::load_scenario_source(file, static_cast<std::uint64_t>(std::max(0L, a.seed)));
}

/// Renders the scenario (written as a sequence unless --bench) and prints the timing.
int render(const SimArgs& a) {
  const sim::ScenarioSource src = scenario_of(a);
  const sim::Scenario& s = src.scenario;
  const std::uint64_t sd = a.seed >= 0 ? static_cast<std::uint64_t>(a.seed) : s.seed;
  sim::WorldOptions opt;
  opt.width_px = a.size.width;
  opt.height_px = a.size.height;
  opt.effects = !a.clean;
  const double b0 = thread_cpu_ms();
  sim::World world(s, sd, opt);
  const double build_ms = thread_cpu_ms() - b0;
  const int n = a.frames >= 0 ? std::min<int>(static_cast<int>(a.frames), world.frame_count())
                              : world.frame_count();
  std::unique_ptr<sim::SequenceWriter> writer;
  if (a.bench.empty()) {
    writer = std::make_unique<sim::SequenceWriter>(
        a.out, world, sd, sim::SequenceWriterOptions{static_cast<int>(a.every), true, src.yaml});
  }
  std::vector<double> ms, cpu_ms;
  for (int i = 0; i < n; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    const sim::SimFrame f = world.step();
    cpu_ms.push_back(thread_cpu_ms() - c0);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (writer) writer->write(f);
  }
  if (writer) writer->close();
  const auto& k = world.camera().intrinsics();
  std::printf("%s: %d frames %dx%d, seed %llu%s%s\n", s.name.c_str(), n, k.width_px, k.height_px,
              static_cast<unsigned long long>(sd), writer ? " -> " : "",
              writer ? a.out.c_str() : "");
  std::printf("world build (model, background): %.0f ms thread CPU\n", build_ms);
  std::printf(
      "render: median %.2f ms wall, %.2f ms thread CPU per %dx%d frame (one thread, %zu "
      "frames)\n",
      eval::median(ms), eval::median(cpu_ms), k.width_px, k.height_px, ms.size());
  return 0;
}

}  // namespace

int cmd_sim(int argc, char** argv) {
  Command app{
      "Renders a scenario of the synthetic world:\n"
      "  twinsight sim --scenario FILE --out DIR [--seed N] [--frames N] [--every N]\n"
      "                [--size WxH] [--clean]\n"
      "  twinsight sim --random --seed N --out DIR [--use train|eval] [...]\n"
      "  twinsight sim --contact-sheet OUT.png [--seed N]\n"
      "  twinsight sim --bench FILE [--frames N] [--size WxH]",
      "twinsight sim"};
  SimArgs a;
  add_sim_options(app, a);
  if (const auto rc = app.read(argc, argv)) return *rc;
  // One core: OpenCV's own worker threads off, so the figures are single-threaded.
  cv::setNumThreads(0);
  return app.run(1, [&] {
    if (!a.sheet.empty()) return contact_sheet(a.sheet, a.seed);
    if (const std::string wrong = check_inputs(a); !wrong.empty()) return app.usage_error(wrong);
    return render(a);
  });
}

}  // namespace twinsight::tools
