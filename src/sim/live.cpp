#include "twinsight/sim/live.hpp"

#include <filesystem>
#include <stdexcept>
#include <thread>

namespace twinsight::sim {

std::string resolve_scenario(const std::string& name_or_path) {
  if (std::filesystem::exists(name_or_path)) return name_or_path;
  const std::string src =
      std::string(TWINSIGHT_SOURCE_DIR) + "/config/scenarios/" + name_or_path + ".yaml";
  if (std::filesystem::exists(src)) return src;
  const std::string share =
      std::string(TWINSIGHT_DATA_DIR) + "/scenarios/" + name_or_path + ".yaml";
  if (std::filesystem::exists(share)) return share;
  throw std::runtime_error("sim:" + name_or_path + ": no such scenario file (looked for " + src +
                           " and " + share + ")");
}

LiveSim::LiveSim(const LiveSimConfig& config) : config_(config) {
  scenario_ = load_scenario(resolve_scenario(config.scenario));
  seed_ = config.seed >= 0 ? static_cast<std::uint64_t>(config.seed) : scenario_.seed;
  WorldOptions o;
  o.width_px = config.width_px;
  o.height_px = config.height_px;
  world_ = std::make_unique<World>(scenario_, seed_, o);
  if (!config.heading_address.empty()) {
    std::vector<int> ids;
    for (const auto& r : scenario_.robots) ids.push_back(r.id);
    sender_ = std::make_unique<LiveHeadingSender>(
        io_, ids, config.heading_address, static_cast<std::uint16_t>(config.heading_port),
        static_cast<std::uint16_t>(config.first_source_port));
  }
}

LiveSim::~LiveSim() = default;

void LiveSim::send_until(TimeNs sim_ns) {
  if (sender_) sender_->send_due(sim_ns);
}

Status LiveSim::read(Frame& out) {
  if (world_->done()) {
    if (!config_.loop)
      return Status::error(StatusCode::kEndOfStream, "sim:" + scenario_.name + ": end of scenario");
    sim_offset_ns_ = last_.stamp_ns + from_seconds(1.0 / scenario_.fps) - WorldOptions{}.start_ns;
    ++seed_;
    WorldOptions o;
    o.width_px = config_.width_px;
    o.height_px = config_.height_px;
    o.start_ns += sim_offset_ns_;
    world_ = std::make_unique<World>(scenario_, seed_, o);
  }
  SimFrame f = world_->step();
  if (!started_) {
    base_ns_ = monotonic_now() - f.stamp_ns;
    started_ = true;
  }
  // Broadcast stamps on the observer's clock domain (plus each robot's offset).
  for (auto& h : f.headings) h.sender_stamp_ns += base_ns_;
  if (sender_) sender_->enqueue(f.headings);
  if (config_.paced) {
    // Wait for the frame's instant, sending broadcasts as they come due.
    while (true) {
      const TimeNs now_sim = monotonic_now() - base_ns_;
      send_until(now_sim);
      if (now_sim >= f.stamp_ns) break;
      std::this_thread::sleep_for(
          std::chrono::nanoseconds(std::min<TimeNs>(f.stamp_ns - now_sim, 2'000'000)));
    }
  } else {
    send_until(f.stamp_ns);
  }
  out.bgr = f.bgr;
  out.stamp_ns = f.stamp_ns + base_ns_;
  out.seq = seq_++;
  last_ = std::move(f);
  return Status::ok();
}

boost::asio::ip::udp::endpoint LiveSim::source_of(int robot_id) const {
  return sender_ ? sender_->source_of(robot_id) : boost::asio::ip::udp::endpoint{};
}

const LiveSenderCounters* LiveSim::sender_counters() const {
  return sender_ ? &sender_->counters() : nullptr;
}

}  // namespace twinsight::sim
