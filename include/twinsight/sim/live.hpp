// Live synthetic source: renders a scenario frame by frame in real time and
// sends the robots' heading broadcasts as NimbRo datagrams over UDP when the
// network model delivers them. Meant to be wrapped by io's `sim:<scenario>`
// FrameSource (read() has the same contract as io::FrameSource::read()).
// Owned by the capture thread (thread-compatible); no threads inside; it
// blocks in read() to keep the scenario's frame rate when paced.
#pragma once
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "twinsight/core/frame.hpp"
#include "twinsight/core/status.hpp"
#include "twinsight/sim/broadcast.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::sim {

struct LiveSimConfig {
  std::string scenario;                       ///< Name ("crossing") or path to a YAML file.
  std::int64_t seed = -1;                     ///< -1 = the scenario's seed.
  std::string heading_address = "127.0.0.1";  ///< Where the broadcasts go ("" = none).
  int heading_port = 17001;
  int first_source_port = 0;        ///< Robot i sends from this + i (0 = ephemeral).
  bool paced = true;                ///< Keep real time (else as fast as possible).
  bool loop = true;                 ///< Restart (next seed) at the end.
  int width_px = 0, height_px = 0;  ///< Render size; 0 = the scenario's.
};

/// "crossing" -> config/scenarios/crossing.yaml of the source tree (or the
/// installed share dir); an existing path is returned unchanged. Throws
/// std::runtime_error naming what it looked for.
std::string resolve_scenario(const std::string& name_or_path);

class LiveSim {
 public:
  /// Loads the scenario and opens the sockets; throws at start-up with a
  /// message naming the scenario or address.
  explicit LiveSim(const LiveSimConfig& config);
  ~LiveSim();

  /// The next frame, stamped on CLOCK_MONOTONIC; broadcasts due before it are
  /// sent first. kEndOfStream when the scenario ends and loop is off.
  Status read(Frame& out);
  /// Ground truth of the frame last returned by read().
  [[nodiscard]] const SimFrame& last() const { return last_; }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  /// The source endpoint of a robot's broadcasts (for the receiver's robot map).
  [[nodiscard]] boost::asio::ip::udp::endpoint source_of(int robot_id) const;
  [[nodiscard]] const LiveSenderCounters* sender_counters() const;

 private:
  void send_until(TimeNs sim_ns);
  LiveSimConfig config_;
  Scenario scenario_;
  std::uint64_t seed_;
  std::unique_ptr<World> world_;
  boost::asio::io_context io_;
  std::unique_ptr<LiveHeadingSender> sender_;
  SimFrame last_;
  TimeNs base_ns_ = 0;        ///< monotonic = sim + base
  TimeNs sim_offset_ns_ = 0;  ///< Added to the world's clock across loops.
  std::uint64_t seq_ = 0;
  bool started_ = false;
};

}  // namespace twinsight::sim
