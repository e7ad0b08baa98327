#include "twinsight/sim/live.hpp"

#include <filesystem>
#include <stdexcept>
#include <thread>

#include "twinsight/core/paths.hpp"

namespace twinsight::sim {

std::string resolve_scenario(const std::string& name_or_path) {
  if (std::filesystem::exists(name_or_path)) return name_or_path;
  const std::string named = data_layout().scenario_dir + "/" + name_or_path + ".yaml";
  if (std::filesystem::exists(named)) return named;
  throw std::runtime_error("sim:" + name_or_path + ": no such scenario file (looked for " +
                           named + ")");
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

LiveSim::~LiveSim() {
  if (broadcaster_.joinable()) {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    wake_.notify_one();
    broadcaster_.join();
  }
}

void LiveSim::enqueue(const std::vector<HeadingMessage>& headings) {
  if (!sender_) return;
  {
    const std::lock_guard<std::mutex> lock(mu_);
    sender_->enqueue(headings);
  }
  wake_.notify_one();
}

void LiveSim::broadcast_loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    // base_ns_ is fixed before the thread starts. The queue lock is not held while sending:
    // read() never waits for a socket.
    const std::vector<HeadingMessage> due = sender_->take_due(monotonic_now() - base_ns_);
    if (!due.empty()) {
      lock.unlock();
      {
        const std::lock_guard<std::mutex> sockets(send_mu_);
        for (const HeadingMessage& m : due) (void)sender_->send(m);
      }
      lock.lock();
      continue;  // more may have come due meanwhile
    }
    wake_.wait_for(lock, std::chrono::milliseconds(2));
  }
}

Status LiveSim::read(Frame& out) {
  if (config_.paced && started_) skip_late_frames();
  if (world_->done()) {
    if (!config_.loop)
      return Status::error(StatusCode::kEndOfStream, "sim:" + scenario_.name + ": end of scenario");
    sim_offset_ns_ = world_->next_stamp_ns() - WorldOptions{}.start_ns;  // skipped ones too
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
    if (config_.paced && sender_) broadcaster_ = std::thread([this] { broadcast_loop(); });
  }
  // Broadcast stamps on the observer's clock domain (plus each robot's offset).
  for (auto& h : f.headings) h.sender_stamp_ns += base_ns_;
  enqueue(f.headings);
  if (config_.paced) {
    // Wait for the frame's instant (the broadcaster sends what comes due meanwhile).
    const TimeNs now_sim = monotonic_now() - base_ns_;
    if (now_sim < f.stamp_ns)
      std::this_thread::sleep_for(std::chrono::nanoseconds(f.stamp_ns - now_sim));
  } else if (sender_) {
    sender_->send_due(f.stamp_ns);
  }
  out.bgr = f.bgr;
  out.stamp_ns = f.stamp_ns + base_ns_;
  out.seq = seq_++;  // skipped frames leave gaps, as a camera's sequence numbers do
  last_ = std::move(f);
  return Status::ok();
}

void LiveSim::skip_late_frames() {
  // Frames whose instant passed more than a frame period ago are missed, as a camera's are
  // when its reader is late: the world moves on without rendering them (their broadcasts
  // still go out), so frame stamps keep real time whatever the rendering speed.
  const TimeNs period = from_seconds(1.0 / scenario_.fps);
  while (!world_->done() && world_->next_stamp_ns() + period <= monotonic_now() - base_ns_) {
    SimFrame s = world_->skip();
    for (auto& h : s.headings) h.sender_stamp_ns += base_ns_;
    enqueue(s.headings);
    ++seq_;
    ++skipped_;
  }
}

boost::asio::ip::udp::endpoint LiveSim::source_of(int robot_id) const {
  const std::lock_guard<std::mutex> lock(send_mu_);
  return sender_ ? sender_->source_of(robot_id) : boost::asio::ip::udp::endpoint{};
}

LiveSenderCounters LiveSim::sender_counters() const {
  const std::scoped_lock lock(mu_, send_mu_);
  return sender_ ? sender_->counters() : LiveSenderCounters{};
}

}  // namespace twinsight::sim
