// The daemon's stages: thin wrappers that run the steps of one shared
// pipeline::FrameProcessor (owned by the pipeline thread) in order.
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "twinsight/daemon/pipeline.hpp"

namespace twinsight::daemon {
namespace {

/// State shared by the stages; pipeline thread only.
struct Chain {
  Chain(const AppConfig& cfg, net::HeadingReceiver* rx, net::ObserverStore* obs)
      : config(cfg.processor()),
        kinematics(cfg.kinematics),
        size(cfg.source.width_px, cfg.source.height_px),
        proc(std::make_unique<pipeline::FrameProcessor>(config, size)),
        store(cfg.heading_store),
        lookup(store, cfg.identifier.robot_ids),
        receiver(rx),
        observer(obs) {
    if (const std::string w = detect::clamp_warning("detector.min_window_h_px", proc->min_window_h_clamp());
        !w.empty()) {
      spdlog::warn("{}", w);
    }
  }

  /// Frames of another size than configured: rebuild (C_max, tracker image size).
  void ensure_size(cv::Size s) {
    if (s == size || s.area() == 0) return;
    spdlog::warn("frames are {}x{}, not the configured {}x{}: rebuilding the tracker", s.width,
                 s.height, size.width, size.height);
    size = s;
    proc = std::make_unique<pipeline::FrameProcessor>(config, size);
  }

  pipeline::ProcessorConfig config;
  geometry::KinematicChainConfig kinematics;
  cv::Size size;
  std::unique_ptr<pipeline::FrameProcessor> proc;
  net::HeadingStore store;
  pipeline::StoreLookup lookup;
  net::HeadingReceiver* receiver;
  net::ObserverStore* observer;  // null: a fixed camera
};

template <typename F>
class ChainStage final : public Stage {
 public:
  ChainStage(const char* name, std::shared_ptr<Chain> chain, F step)
      : name_(name), chain_(std::move(chain)), step_(step) {}
  [[nodiscard]] const char* name() const override { return name_; }
  Status run(const Frame& frame, FrameResult& result) override {
    if (frame.bgr.empty()) return Status::error(StatusCode::kInvalidInput, "empty frame");
    step_(*chain_, frame, result.out);
    return Status::ok();
  }

 private:
  const char* name_;
  std::shared_ptr<Chain> chain_;
  F step_;
};

template <typename F>
std::unique_ptr<Stage> make_stage(const char* name, std::shared_ptr<Chain> chain, F step) {
  return std::make_unique<ChainStage<F>>(name, std::move(chain), step);
}

/// Tunables from a new config snapshot (restart-only keys are kept by the reload plan).
class ConfigureStage final : public Stage {
 public:
  explicit ConfigureStage(std::shared_ptr<Chain> chain) : chain_(std::move(chain)) {}
  [[nodiscard]] const char* name() const override { return "config"; }
  void configure(const AppConfig& cfg) override {
    chain_->config = cfg.processor();
    chain_->kinematics = cfg.kinematics;
    chain_->proc->set_tunables(chain_->config);
  }
  Status run(const Frame& frame, FrameResult& result) override {
    chain_->ensure_size(frame.bgr.size());
    if (chain_->receiver != nullptr) chain_->receiver->drain(chain_->store);
    // The camera pose at this frame's capture stamp; stale or missing inputs are flagged in
    // result.observer (and counted by the store), never silently replaced.
    const geometry::CameraConfig& cam = chain_->config.camera;
    result.observer = chain_->observer == nullptr
                          ? pipeline::static_observer_frame(cam)
                          : pipeline::resolve_observer_frame(
                                chain_->observer->sample_at(frame.stamp_ns), cam,
                                chain_->kinematics);
    chain_->proc->set_camera_pose(result.observer.camera, result.observer.heading_rad);
    return Status::ok();
  }

 private:
  std::shared_ptr<Chain> chain_;
};

}  // namespace

void add_default_stages(Pipeline& pipeline, const AppConfig& cfg, net::HeadingReceiver* receiver,
                        net::ObserverStore* observer) {
  auto chain = std::make_shared<Chain>(cfg, receiver, observer);
  const pipeline::ProcessorConfig& pc = chain->config;
  spdlog::debug(
      "models loaded: detector {}, heading {} ({}), calibration {}; {}x{} frames",
      pc.detector.model_path.empty() ? detect::default_model_path() : pc.detector.model_path,
      pc.heading.model_path, chain->proc->has_heading_model() ? "on" : "off",
      pc.camera.calibration_file, chain->size.width, chain->size.height);
  pipeline.add_stage(std::make_unique<ConfigureStage>(chain));
  pipeline.add_stage(make_stage("detect", chain, [](Chain& c, const Frame& f, pipeline::FrameOutput& o) {
    c.proc->detect(f.bgr, o);
  }));
  pipeline.add_stage(make_stage("heading", chain, [](Chain& c, const Frame& f, pipeline::FrameOutput& o) {
    c.proc->estimate_headings(f.bgr, o);
  }));
  pipeline.add_stage(make_stage("foot", chain, [](Chain& c, const Frame& f, pipeline::FrameOutput& o) {
    c.proc->refine_feet(f.bgr, o);
  }));
  pipeline.add_stage(make_stage("ground", chain, [](Chain& c, const Frame&, pipeline::FrameOutput& o) {
    c.proc->locate(o);
  }));
  pipeline.add_stage(make_stage("track", chain, [](Chain& c, const Frame& f, pipeline::FrameOutput& o) {
    c.proc->track(f.stamp_ns, o);
  }));
  pipeline.add_stage(make_stage("identify", chain, [](Chain& c, const Frame& f, pipeline::FrameOutput& o) {
    c.proc->identify(c.lookup, f.stamp_ns, o);
  }));
}

}  // namespace twinsight::daemon
