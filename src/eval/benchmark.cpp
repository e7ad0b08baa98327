#include "twinsight/eval/benchmark.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "twinsight/core/angle.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/sim/random_scenario.hpp"
#include "twinsight/sim/sequence_writer.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::eval {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The scenario of an entry and the YAML text that defines it.
sim::ScenarioSource scenario_of(const SuiteEntry& e) {
  if (e.kind == SuiteKind::kNamed) return sim::load_scenario_source(e.scenario_file, e.seed);
  return sim::draw_random_scenario({}, e.seed, sim::ScenarioUse::kEval);
}

ScenarioTraits traits_of(const sim::Scenario& s) {
  ScenarioTraits t;
  t.camera_height_m = s.observer.cam_height_m;
  t.light_level = s.lighting.intensity;
  t.robots = static_cast<int>(s.robots.size());
  for (const auto& r : s.robots) t.opponents += r.team == sim::RobotTeam::kOpponent ? 1 : 0;
  t.horizontal_fov_deg =
      rad_to_deg(2.0 * std::atan(s.intrinsics.width_px / 2.0 / s.intrinsics.fx_px));
  return t;
}

/// The marker of a complete render: the frame count it holds.
std::string complete_marker(int frames) { return "frames: " + std::to_string(frames) + "\n"; }

/// Writes `d`'s sequence (truth, broadcasts, camera; images only with `keep_images`)
/// into `dir` unless the cache holds exactly this scenario; true when written.
bool render_cached(const sim::ScenarioSource& d, std::uint64_t seed, const std::string& dir,
                   int max_frames, bool keep_images) {
  const int all = d.scenario.frame_count();
  const int n = max_frames < 0 ? all : std::min(max_frames, all);
  const std::string marker = dir + "/.complete";
  const std::string expected = complete_marker(n) + (keep_images ? "images: kept\n" : "");
  if (fs::exists(marker) && read_text(marker) == expected &&
      read_text(dir + "/scenario.yaml") == d.yaml) {
    return false;
  }
  fs::remove_all(dir);
  sim::World world(d.scenario, seed);
  {
    sim::SequenceWriter writer(dir, world, seed,
                               sim::SequenceWriterOptions{1, keep_images, d.yaml});
    for (int i = 0; i < n; ++i) writer.write(world.step());
  }
  std::ofstream(marker) << expected;
  return true;
}

ScenarioResult run_entry(const SuiteEntry& e, const pipeline::ProcessorConfig& processor,
                         const net::HeadingStoreConfig& heading_store,
                         const BenchmarkOptions& options) {
  const sim::ScenarioSource d = scenario_of(e);
  const std::string dir = options.cache_dir + "/" + e.name;
  ScenarioResult r;
  r.entry = e;
  r.traits = traits_of(d.scenario);
  // A moving observer re-renders the static scene every frame (seconds per frame): its
  // frames are kept as PNG rather than rendered twice.
  const bool keep_images = options.keep_images || d.scenario.camera_motion.enabled;
  r.rendered = render_cached(d, e.seed, dir, options.max_frames, keep_images);
  const dataset::Sequence seq = dataset::load_sequence(dir);
  pipeline::ProcessorConfig cfg = processor;
  cfg.identifier.robot_ids = team_of(seq);  // the team configures its own roster
  RunOptions run;
  run.max_frames = options.max_frames;
  // Without kept images, the world renders each frame again (deterministic: the same
  // pixels as a written sequence; cheaper than decoding a 720p PNG).
  std::unique_ptr<sim::World> world;
  if (!keep_images) {
    world = std::make_unique<sim::World>(d.scenario, e.seed);
    run.frame_image = [&world](int i) {
      if (world->frame_index() != i) throw std::runtime_error("frames asked for out of order");
      return world->step().bgr;
    };
  }
  const RunResult res = run_sequence(seq, cfg, heading_store, {}, run);
  r.table = res.table;
  r.mot = res.mot;
  r.median_frame_ms = res.median_frame_ms();
  return r;
}

}  // namespace

std::vector<SuiteEntry> benchmark_suite(int random_count, bool named, SeedRange range) {
  const std::uint64_t first = range == SeedRange::kEvaluation ? kEvalSeedFirst : kDevSeedFirst;
  std::vector<SuiteEntry> suite;
  for (int i = 1; i <= random_count; ++i) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
    suite.push_back({"random_" + std::to_string(seed), SuiteKind::kRandom, seed, "", false});
  }
  if (!named) return suite;
  for (const std::string& file : sim::scenario_files()) {
    if (sim::is_random_scenario_file(file)) continue;
    const sim::Scenario s = sim::load_scenario(file);
    if (s.use != sim::ScenarioUse::kEval) continue;
    const std::string name = range == SeedRange::kEvaluation ? s.name : s.name + "_dev";
    suite.push_back({name, SuiteKind::kNamed, first, file, s.camera_motion.enabled});
  }
  return suite;
}

std::vector<ScenarioResult> run_benchmark(const std::vector<SuiteEntry>& suite,
                                          const pipeline::ProcessorConfig& processor,
                                          const net::HeadingStoreConfig& heading_store,
                                          const BenchmarkOptions& options) {
  fs::create_directories(options.cache_dir);
  std::vector<ScenarioResult> results(suite.size());
  std::vector<std::exception_ptr> errors(suite.size());
  // Work order: scenarios with a moving observer (slow renders) first, so they overlap
  // the others; results stay in suite order.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < suite.size(); ++i) order.push_back(i);
  std::stable_partition(order.begin(), order.end(),
                        [&](std::size_t i) { return suite[i].moving_observer; });
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  auto worker = [&] {
    for (std::size_t k = next++; k < suite.size(); k = next++) {
      const std::size_t i = order[k];
      try {
        results[i] = run_entry(suite[i], processor, heading_store, options);
        if (options.on_result) {
          const std::lock_guard<std::mutex> lock(report_mutex);
          options.on_result(results[i]);
        }
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, options.jobs); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < suite.size(); ++i) {
    if (!errors[i]) continue;
    try {
      std::rethrow_exception(errors[i]);
    } catch (const std::exception& e) {
      throw std::runtime_error(suite[i].name + ": " + e.what());
    }
  }
  return results;
}

void accumulate(Table1& into, const Table1& t) {
  into.frames += t.frames;
  into.eligible += t.eligible;
  into.detected += t.detected;
  into.false_positives += t.false_positives;
  into.false_positives_strict += t.false_positives_strict;
  into.ignored_detections += t.ignored_detections;
  into.fallen_frames += t.fallen_frames;
  into.fallen_detected += t.fallen_detected;
  into.foot_total += t.foot_total;
  into.foot_ok += t.foot_ok;
  into.heading_total += t.heading_total;
  into.heading_ok += t.heading_ok;
  into.heading_abs_error_sum_rad += t.heading_abs_error_sum_rad;
  into.ground_total += t.ground_total;
  into.ground_rel_errors.insert(into.ground_rel_errors.end(), t.ground_rel_errors.begin(),
                                t.ground_rel_errors.end());
  into.id_frames += t.id_frames;
  into.id_frames_right += t.id_frames_right;
  // Robots of different scenarios are different robots: keys are made unique by offset.
  const int base = into.id_switches.empty() ? 0 : into.id_switches.rbegin()->first + 1000;
  const int lbase =
      into.id_labelled_frames.empty() ? 0 : into.id_labelled_frames.rbegin()->first + 1000;
  const int offset = std::max(base, lbase);
  for (const auto& [id, n] : t.id_switches) into.id_switches[offset + id] += n;
  for (const auto& [id, n] : t.id_labelled_frames) into.id_labelled_frames[offset + id] += n;
  into.opponent_frames += t.opponent_frames;
  into.opponent_labelled_frames += t.opponent_labelled_frames;
  into.robot_frames.insert(into.robot_frames.end(), t.robot_frames.begin(), t.robot_frames.end());
}

double switches_per_1000_robot_frames(const Table1& t) {
  long frames = 0;
  for (const auto& [id, n] : t.id_labelled_frames) frames += n;
  return frames > 0 ? 1000.0 * t.total_id_switches() / static_cast<double>(frames) : 0.0;
}

}  // namespace twinsight::eval
