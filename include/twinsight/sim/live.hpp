// Live synthetic source: renders a scenario frame by frame in real time and
// sends the robots' heading broadcasts as NimbRo datagrams over UDP when the
// network model delivers them. Meant to be wrapped by io's `sim:<scenario>`
// FrameSource (read() has the same contract as io::FrameSource::read()).
// Owned by the capture thread (thread-compatible). Paced, it keeps real time as the world
// would: read() blocks until the frame's instant; a frame whose instant read() came too late
// for (slow rendering or a slow reader) is skipped, as a camera's would be; and the robots'
// broadcasts go out from a thread of their own (the robots' radios), on time whatever the
// rendering speed. Unpaced, no thread: broadcasts go out in read(), in sim time.
#pragma once
#include <boost/asio/io_context.hpp>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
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

/// "crossing" -> crossing.yaml in data_layout().scenario_dir (config/scenarios of the
/// source tree, or the installed share dir's scenarios/); an existing path is returned
/// unchanged. Throws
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
  /// A snapshot of the broadcast counters (all zero without broadcasts); thread-safe.
  [[nodiscard]] LiveSenderCounters sender_counters() const;
  /// Frames not rendered because read() came too late for them (paced only).
  [[nodiscard]] std::uint64_t frames_skipped() const { return skipped_; }

 private:
  void enqueue(const std::vector<HeadingMessage>& headings);
  void skip_late_frames();
  void broadcast_loop();  ///< The broadcaster thread (paced only).
  LiveSimConfig config_;
  Scenario scenario_;
  std::uint64_t seed_;
  std::unique_ptr<World> world_;
  boost::asio::io_context io_;
  /// Once broadcaster_ runs: its queue guarded by mu_, its sockets and sent/error counts by
  /// send_mu_ (LiveHeadingSender::take_due / send).
  std::unique_ptr<LiveHeadingSender> sender_;
  mutable std::mutex mu_;
  mutable std::mutex send_mu_;
  std::condition_variable wake_;
  bool stop_ = false;  ///< Guarded by mu_.
  std::thread broadcaster_;
  SimFrame last_;
  TimeNs base_ns_ = 0;        ///< monotonic = sim + base
  TimeNs sim_offset_ns_ = 0;  ///< Added to the world's clock across loops.
  std::uint64_t seq_ = 0;
  std::uint64_t skipped_ = 0;
  bool started_ = false;
};

}  // namespace twinsight::sim
