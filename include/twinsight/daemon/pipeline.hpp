// The per-frame pipeline: runs its stages in order on one frame, times each,
// and hands the frame's result to an output callback (where the pose sender
// goes). Owned by the pipeline thread (thread-compatible), except stats(),
// whose counters are atomics readable from any thread.
//
// Stages are added before the first frame (add_stage). The lead adds, in
// order: detector, heading, foot, ground projection, tracker, identifier
// (see add_default_stages() in src/daemon/stages.cpp). Until then the
// pipeline runs no stage and produces empty results: no made-up data.
#pragma once
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "twinsight/core/frame.hpp"
#include "twinsight/core/observation.hpp"
#include "twinsight/core/status.hpp"
#include "twinsight/daemon/app_config.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/observer_state.hpp"
#include "twinsight/pipeline/frame_processor.hpp"
#include "twinsight/pipeline/observer_frame.hpp"

namespace twinsight::daemon {

/// What the stages made of one frame. Plain data, filled stage by stage.
struct FrameResult {
  std::uint64_t seq = 0;              ///< Frame::seq.
  TimeNs stamp_ns = 0;                ///< Frame::stamp_ns (exposure time).
  TimeNs captured_ns = 0;             ///< Frame::captured_ns (capture thread got it).
  TimeNs done_ns = 0;                 ///< CLOCK_MONOTONIC when the last stage finished.
  std::uint64_t config_generation = 0;
  /// detector -> heading -> foot -> ground -> tracklets -> identified robots.
  pipeline::FrameOutput out;
  /// The camera pose and observer state this frame used (the "config" stage sets it from
  /// the observer's state at stamp_ns, or the static camera), with its input flags.
  pipeline::ObserverFrame observer;
};

/// One processing step. Runs on the pipeline thread only.
class Stage {
 public:
  virtual ~Stage() = default;
  /// Short name for the status line, e.g. "detect".
  [[nodiscard]] virtual const char* name() const = 0;
  /// Before the first frame and on every new config snapshot: pick up tunables.
  virtual void configure(const AppConfig& /*cfg*/) {}
  /// Reads `frame`, adds to `result`. Not ok: counted as this stage's failure,
  /// the following stages still run.
  virtual Status run(const Frame& frame, FrameResult& result) = 0;
};

/// Counters per stage; atomics, readable from any thread.
struct StageCounters {
  std::string name;
  std::atomic<std::uint64_t> runs{0};
  std::atomic<std::uint64_t> failures{0};
  std::atomic<std::uint64_t> total_ns{0};
};

struct PipelineStats {
  std::atomic<std::uint64_t> frames{0};
  std::atomic<std::uint64_t> total_ns{0};       ///< All stages + output, summed over frames.
  std::atomic<TimeNs> busy_since_ns{0};         ///< Start of the frame in progress; 0 = idle.
  std::deque<StageCounters> stages;             ///< Fixed once the first frame ran.
};

class Pipeline {
 public:
  using Output = std::function<void(const FrameResult&)>;

  explicit Pipeline(std::shared_ptr<const AppConfig> cfg, std::uint64_t generation = 1);
  /// Before the first process() only.
  void add_stage(std::unique_ptr<Stage> stage);
  /// Receives every frame's result on the pipeline thread (the pose sender posts from here).
  void set_output(Output out) { output_ = std::move(out); }
  /// A new config snapshot: stages are reconfigured before the next frame.
  void apply_config(std::shared_ptr<const AppConfig> cfg, std::uint64_t generation);
  /// Runs every stage on `frame`, then the output.
  void process(const Frame& frame);

  [[nodiscard]] const PipelineStats& stats() const { return stats_; }
  [[nodiscard]] std::uint64_t config_generation() const { return generation_; }
  [[nodiscard]] const AppConfig& config() const { return *cfg_; }
  [[nodiscard]] std::size_t stage_count() const { return stages_.size(); }

 private:
  std::shared_ptr<const AppConfig> cfg_;
  std::uint64_t generation_;
  bool configured_ = false;
  std::vector<std::unique_ptr<Stage>> stages_;
  Output output_;
  PipelineStats stats_;
  FrameResult result_;  // reused between frames (keeps vector capacity)
};

/// The daemon's stage list: detect, heading, foot, ground, track, identify, all
/// running one pipeline::FrameProcessor (the same code as the offline tools).
/// Loads the models and the calibration now (throws std::runtime_error naming
/// the file: a start-up failure). `receiver` (may be null) is drained into the
/// pipeline's heading store once per frame; it must outlive the pipeline. `observer` (may be
/// null: observer.mode static) is sampled at each frame's stamp for the camera pose and the
/// observer's heading (pipeline::resolve_observer_frame); it must outlive the pipeline.
void add_default_stages(Pipeline& pipeline, const AppConfig& cfg, net::HeadingReceiver* receiver,
                        net::ObserverStore* observer = nullptr);

}  // namespace twinsight::daemon
