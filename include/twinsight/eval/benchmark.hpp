// The benchmark suite (`twinsight benchmark`, docs/evaluation.md): a fixed
// list of randomized evaluation scenarios (seeds from the evaluation range)
// and the named eval scenarios, rendered once into a cache, run through the
// whole chain and scored; pooled, per scenario, worst case and breakdowns.
//
// run_benchmark() renders and scores on `jobs` threads of its own, one
// scenario per thread at a time (each World and FrameProcessor is owned by
// the thread that runs it); results are in suite order whatever `jobs` is.
// Everything else here is pure and thread-compatible.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "twinsight/eval/scorer.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/pipeline/frame_processor.hpp"

namespace twinsight::eval {

/// The seed ranges of docs/evaluation.md: randomized scenarios drawn from
/// them are for training, development (tuning) or evaluation (reporting) only.
inline constexpr std::uint64_t kTrainSeedFirst = 100000, kTrainSeedLast = 199999;
inline constexpr std::uint64_t kDevSeedFirst = 200000, kDevSeedLast = 299999;
inline constexpr std::uint64_t kEvalSeedFirst = 900000, kEvalSeedLast = 999999;

enum class SuiteKind : std::uint8_t { kRandom, kNamed };

/// One scenario of the suite.
struct SuiteEntry {
  std::string name;  ///< Cache folder name: random_<seed> or the named scenario.
  SuiteKind kind = SuiteKind::kRandom;
  std::uint64_t seed = 0;
  std::string scenario_file;     ///< Named scenarios: their YAML file.
  bool moving_observer = false;  ///< camera_motion: slow renders, scheduled first.
};

/// Which seed range a suite draws from (docs/evaluation.md).
enum class SeedRange : std::uint8_t { kEvaluation, kDevelopment };

/// `random_count` randomized scenarios with seeds first + 1 ... of `range` and,
/// when `named`, every scenario file with use: eval at seed `first`.
std::vector<SuiteEntry> benchmark_suite(int random_count, bool named,
                                        SeedRange range = SeedRange::kEvaluation);

/// What a scenario looks like, for the breakdowns.
struct ScenarioTraits {
  double camera_height_m = 0.0;
  double light_level = 0.0;  ///< lighting.intensity.
  int robots = 0;            ///< All robots, opponents included.
  int opponents = 0;
  double horizontal_fov_deg = 0.0;
};

struct ScenarioResult {
  SuiteEntry entry;
  ScenarioTraits traits;
  Table1 table;
  metrics::SequenceReport mot;
  double median_frame_ms = 0.0;
  bool rendered = false;  ///< Rendered by this run (false: read from the cache).
};

struct BenchmarkOptions {
  /// cache_dir/<name>/: each scenario's YAML, truth, broadcasts and camera (kept between
  /// runs; a scenario whose drawn YAML changed is written again).
  std::string cache_dir;
  /// Also keep the frames as PNG (for looking at them); without, the world renders each
  /// frame again while it is scored, which costs less than decoding the PNG (scenarios
  /// with a moving observer, whose renders cost seconds, always keep them).
  bool keep_images = false;
  int jobs = 2;         ///< Threads rendering and scoring scenarios.
  int max_frames = -1;  ///< Per scenario; -1 all (a short run is a smoke test only).
  /// Called when a scenario is done (from the worker thread; serialized by run_benchmark).
  std::function<void(const ScenarioResult&)> on_result;
};

/// Renders (when not cached) and scores every entry with `processor`; the
/// identifier's robot_ids are each sequence's own team. Throws
/// std::runtime_error naming the scenario when a render or a score fails.
std::vector<ScenarioResult> run_benchmark(const std::vector<SuiteEntry>& suite,
                                          const pipeline::ProcessorConfig& processor,
                                          const net::HeadingStoreConfig& heading_store,
                                          const BenchmarkOptions& options);

/// Adds `t`'s counts to `into` (pooling sums counts, never averages rates).
void accumulate(Table1& into, const Table1& t);

/// Identity switches per robot per 1000 labelled robot-frames.
double switches_per_1000_robot_frames(const Table1& t);

}  // namespace twinsight::eval
