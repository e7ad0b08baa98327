// The synthetic world: a scenario's robots, referee, ball and scene rendered
// frame by frame through the observer camera, with exact ground truth from an
// ID buffer and the heading broadcasts sent during each frame.
//
// Usage (offline writer, or the daemon's `sim:<scenario>` source):
//   World world(load_scenario(path), seed);
//   while (!world.done()) { SimFrame f = world.step(); ... }
// Each step() advances the sim clock by 1/fps. Deterministic by seed: the
// same scenario and seed give identical frames, truth and headings.
// Thread-compatible: owned by one thread (the capture thread in live mode);
// no threads inside.
#pragma once
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/sim/camera.hpp"
#include "twinsight/sim/headings.hpp"
#include "twinsight/sim/scenario.hpp"

namespace twinsight::sim {

/// Ground truth of one robot in one frame (a row of gt.csv).
struct SimRobotTruth {
  int robot_id = 0;
  double visible_fraction =
      0.0;       ///< Visible pixels / pixels when rendered alone (out-of-image counts as hidden).
  cv::Rect box;  ///< Visible box from the ID buffer; empty when not visible.
  cv::Point2f foot_px;  ///< Lowest visible robot pixel (mean column of that row).
  double ground_x_m = 0.0, ground_y_m = 0.0;  ///< Ground point under the trunk, observer frame.
  double abs_heading_rad = 0.0;               ///< Field frame.
  double rel_heading_rad = 0.0;               ///< rho = wrap(psi - (psi_obs + bearing)).
  bool fallen = false;
  int visible_px = 0;
  int alone_px = 0;
};

struct SimFrame {
  int index = 0;
  TimeNs stamp_ns = 0;  ///< Sim clock.
  cv::Mat bgr;          ///< 8UC3, render size.
  cv::Mat1b id;         ///< ID buffer (when WorldOptions::keep_id_buffer).
  ObserverPose observer;
  std::vector<SimRobotTruth> robots;     ///< One per scenario robot, in scenario order.
  std::vector<HeadingMessage> headings;  ///< Broadcasts sent during this step.
};

struct WorldOptions {
  int width_px = 0;  ///< Render size; 0 = the scenario's camera size.
  int height_px = 0;
  bool effects = true;  ///< Noise, blur, JPEG; off = clean renders.
  bool keep_id_buffer = false;
  TimeNs start_ns = 1'000'000'000;  ///< Sim clock at frame 0.
};

class World {
 public:
  World(const Scenario& scenario, std::uint64_t seed, const WorldOptions& options = {});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Renders the current instant and advances by one frame.
  SimFrame step();
  /// Advances by one frame without rendering (robots, referee, broadcasts all
  /// move on exactly as with step(); the returned frame has no image and no
  /// robot truth, only index, stamp, observer and headings).
  SimFrame skip();
  [[nodiscard]] bool done() const;
  [[nodiscard]] int frame_index() const;
  /// Sim clock of the frame the next step() or skip() makes, ns.
  [[nodiscard]] TimeNs next_stamp_ns() const;
  [[nodiscard]] int frame_count() const;
  /// The camera at render size (write it as camera.yaml of a sequence).
  [[nodiscard]] const SimCamera& camera() const;
  [[nodiscard]] const Scenario& scenario() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Deterministic per-component seed (splitmix64 of seed, tag and index).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t tag, std::uint64_t index);

}  // namespace twinsight::sim
