// `twinsight sim`: renders a scenario of the synthetic world into a sequence
// (docs/sequence_format.md), a contact sheet, or a render benchmark.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "twinsight/sim/random_scenario.hpp"
#include "twinsight/sim/scenario.hpp"
#include "twinsight/sim/sequence_writer.hpp"
#include "twinsight/sim/world.hpp"
#include "twinsight/tools/args.hpp"

namespace twinsight::tools {
namespace {

void sim_usage(std::FILE* out) {
  std::fprintf(
      out,
      "usage: twinsight sim --scenario FILE --out DIR [--seed N] [--frames N] [--every N]\n"
      "                     [--size WxH] [--clean]\n"
      "       twinsight sim --random --seed N --out DIR [--use train|eval] [...]\n"
      "       twinsight sim --contact-sheet OUT.png [--seed N]\n"
      "       twinsight sim --bench FILE [--frames N] [--size WxH]\n"
      "  --scenario FILE  scenario YAML (config/scenarios/*.yaml); a file with a random:\n"
      "                   block is a distribution: the scenario is drawn by --seed\n"
      "  --random         draw the whole scenario from the documented ranges by --seed\n"
      "                   (docs/sim.md); its YAML is written as DIR/scenario.yaml\n"
      "  --use U          the drawn scenario's use, train or eval (default eval)\n"
      "  --out DIR        sequence folder to write\n"
      "  --seed N         override the scenario's seed\n"
      "  --frames N       render at most N frames\n"
      "  --every N        write the image of every N-th frame (CSV rows for all)\n"
      "  --size WxH       render size (intrinsics scaled; default the scenario's)\n"
      "  --clean          no noise/blur/JPEG\n"
      "  --contact-sheet  one sample frame of every scenario in one PNG\n"
      "  --bench FILE     render only; print the median ms per frame (one core)\n");
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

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

}  // namespace

int cmd_sim(int argc, char** argv) {
  std::string scenario, out, sheet, bench;
  long seed = -1, frames = -1, every = 1;
  int width = 0, height = 0;
  bool clean = false, random = false;
  std::string use = "eval";
  const CommandInfo command{"twinsight sim", sim_usage};
  const ArgsRead read = read_args(argc, argv, command, [&](ArgReader& a) {
    if (a.is("--scenario")) {
      scenario = a.value();
    } else if (a.is("--out")) {
      out = a.value();
    } else if (a.is("--seed")) {
      seed = a.integer<long>();
    } else if (a.is("--frames")) {
      frames = a.integer<long>();
    } else if (a.is("--every")) {
      every = std::max(1L, a.integer<long>());
    } else if (a.is("--size")) {
      const std::string v = a.value();
      if (std::sscanf(v.c_str(), "%dx%d", &width, &height) != 2 || width < 64 || height < 48) {
        a.bad_value(v, "WxH (at least 64x48)");
      }
    } else if (a.is("--clean")) {
      clean = true;
    } else if (a.is("--random")) {
      random = true;
    } else if (a.is("--use")) {
      use = a.value();
      if (use != "train" && use != "eval") a.bad_value(use, "train or eval");
    } else if (a.is("--contact-sheet")) {
      sheet = a.value();
    } else if (a.is("--bench")) {
      bench = a.value();
    } else {
      return false;
    }
    return true;
  });
  if (read != ArgsRead::kRun) return exit_code(read);
  // One core: OpenCV's own worker threads off, so the figures are single-threaded.
  cv::setNumThreads(0);
  try {
    if (!sheet.empty()) return contact_sheet(sheet, seed);
    const std::string file = !bench.empty() ? bench : scenario;
    if ((file.empty() && !random) || (bench.empty() && out.empty())) {
      return usage_error(
          command,
          "give --scenario FILE --out DIR, --random --seed N --out DIR, --bench FILE "
          "or --contact-sheet");
    }
    if ((random || (!file.empty() && sim::is_random_scenario_file(file))) && seed < 0) {
      return usage_error(command, "a randomized scenario needs --seed N");
    }
    const sim::ScenarioSource src =
        random ? sim::draw_random_scenario(
                     {}, static_cast<std::uint64_t>(seed),
                     use == "train" ? sim::ScenarioUse::kTrain : sim::ScenarioUse::kEval)
               : sim::load_scenario_source(file, static_cast<std::uint64_t>(std::max(0L, seed)));
    const sim::Scenario& s = src.scenario;
    const std::uint64_t sd = seed >= 0 ? static_cast<std::uint64_t>(seed) : s.seed;
    sim::WorldOptions opt;
    opt.width_px = width;
    opt.height_px = height;
    opt.effects = !clean;
    timespec b0{}, b1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b0);
    sim::World world(s, sd, opt);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b1);
    const double build_ms = static_cast<double>(b1.tv_sec - b0.tv_sec) * 1e3 +
                            static_cast<double>(b1.tv_nsec - b0.tv_nsec) * 1e-6;
    const int n = frames >= 0 ? std::min<int>(static_cast<int>(frames), world.frame_count())
                              : world.frame_count();
    std::unique_ptr<sim::SequenceWriter> writer;
    if (bench.empty()) {
      writer = std::make_unique<sim::SequenceWriter>(
          out, world, sd, sim::SequenceWriterOptions{static_cast<int>(every), true, src.yaml});
    }
    std::vector<double> ms, cpu_ms;
    auto thread_cpu_ms = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
    };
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
                writer ? out.c_str() : "");
    std::printf("world build (model, background): %.0f ms thread CPU\n", build_ms);
    std::printf(
        "render: median %.2f ms wall, %.2f ms thread CPU per %dx%d frame (one thread, %zu "
        "frames)\n",
        median(ms), median(cpu_ms), k.width_px, k.height_px, ms.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twinsight sim: %s\n", e.what());
    return 1;
  }
}

}  // namespace twinsight::tools
