// `sim:SCENARIO`: the synthetic world as a live camera. Renders frames in real
// time (or as fast as possible) and sends the simulated robots' heading
// broadcasts as real NimbRo datagrams over UDP, one source port per robot
// (source.sim.first_source_port + index). Owned by the capture thread.
#pragma once
#include <memory>
#include <string>

#include "twinsight/io/frame_source.hpp"
#include "twinsight/io/source_config.hpp"

namespace twinsight::sim {
class LiveSim;
}

namespace twinsight::io {

class SimSource final : public FrameSource {
 public:
  explicit SimSource(SourceConfig cfg);
  ~SimSource() override;
  Status open() override;
  Status read(Frame& out) override;
  void close() override;
  [[nodiscard]] std::string describe() const override { return "sim:" + cfg_.target; }

 private:
  SourceConfig cfg_;
  std::unique_ptr<sim::LiveSim> live_;
};

}  // namespace twinsight::io
