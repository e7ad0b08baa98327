#include "twinsight/daemon/pipeline.hpp"

#include <stdexcept>

namespace twinsight::daemon {

Pipeline::Pipeline(std::shared_ptr<const AppConfig> cfg, std::uint64_t generation)
    : cfg_(std::move(cfg)), generation_(generation) {
  if (!cfg_) throw std::invalid_argument("Pipeline: null config");
}

void Pipeline::add_stage(std::unique_ptr<Stage> stage) {
  if (stats_.frames.load() != 0) throw std::logic_error("Pipeline: add_stage after the first frame");
  stats_.stages.emplace_back().name = stage->name();
  stages_.push_back(std::move(stage));
  configured_ = false;
}

void Pipeline::apply_config(std::shared_ptr<const AppConfig> cfg, std::uint64_t generation) {
  if (!cfg) return;
  cfg_ = std::move(cfg);
  generation_ = generation;
  configured_ = false;
}

void Pipeline::process(const Frame& frame) {
  const TimeNs start = monotonic_now();
  stats_.busy_since_ns.store(start);
  if (!configured_) {
    for (auto& s : stages_) s->configure(*cfg_);
    configured_ = true;
  }
  result_.seq = frame.seq;
  result_.stamp_ns = frame.stamp_ns;
  result_.captured_ns = frame.captured_ns;
  result_.config_generation = generation_;
  result_.out.observations.clear();
  result_.out.stamp_ns = frame.stamp_ns;
  TimeNs t0 = start;
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const Status st = stages_[i]->run(frame, result_);
    const TimeNs t1 = monotonic_now();
    StageCounters& c = stats_.stages[i];
    c.runs.fetch_add(1, std::memory_order_relaxed);
    c.total_ns.fetch_add(static_cast<std::uint64_t>(t1 - t0), std::memory_order_relaxed);
    if (!st.is_ok()) c.failures.fetch_add(1, std::memory_order_relaxed);
    t0 = t1;
  }
  result_.done_ns = t0;
  if (output_) output_(result_);
  stats_.total_ns.fetch_add(static_cast<std::uint64_t>(monotonic_now() - start),
                            std::memory_order_relaxed);
  stats_.frames.fetch_add(1, std::memory_order_release);
  stats_.busy_since_ns.store(0);
}

}  // namespace twinsight::daemon
