#include "twinsight/io/sim_source.hpp"

#include <exception>

#include "twinsight/sim/live.hpp"

namespace twinsight::io {

SimSource::SimSource(SourceConfig cfg) : cfg_(std::move(cfg)) {}
SimSource::~SimSource() = default;

Status SimSource::open() {
  try {
    sim::LiveSimConfig c;
    c.scenario = cfg_.target;
    c.seed = cfg_.sim.seed;
    c.heading_address = cfg_.sim.heading_address;
    c.heading_port = cfg_.sim.heading_port;
    c.first_source_port = cfg_.sim.first_source_port;
    c.paced = cfg_.sim.paced;
    c.loop = cfg_.on_end != EndAction::kStop;
    c.width_px = cfg_.width_px;
    c.height_px = cfg_.height_px;
    live_ = std::make_unique<sim::LiveSim>(c);
  } catch (const std::exception& e) {
    live_.reset();
    return Status::error(StatusCode::kNotFound, describe() + ": " + e.what());
  }
  return Status::ok();
}

Status SimSource::read(Frame& out) {
  if (!live_) return Status::error(StatusCode::kUnavailable, describe() + ": not open");
  return live_->read(out);
}

void SimSource::close() { live_.reset(); }

}  // namespace twinsight::io
