// Robot behaviour and motion: scripted actions (walk to, turn in place, side
// steps, kicks, falling and getting up, standing, random walks) advanced in
// fixed time steps, and the joint angles of the gait for a state.
// Deterministic by seed (std::mt19937_64, never time-based). Thread-compatible;
// owned by the World that steps it.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "twinsight/sim/robot_model.hpp"
#include "twinsight/sim/scenario.hpp"

namespace twinsight::sim {

enum class MotionMode : std::uint8_t {
  kStand,
  kWalk,
  kTurn,
  kSideStep,
  kKick,
  kFalling,
  kLying,
  kGettingUp
};

struct RobotState {
  double x_m = 0.0, y_m = 0.0;  ///< Ground point under the trunk, field frame.
  double yaw_rad = 0.0;         ///< Absolute heading, field frame.
  MotionMode mode = MotionMode::kStand;
  double mode_time_s = 0.0;  ///< Time since the mode started.
  double gait_phase_rad = 0.0;
  double step_scale = 0.0;  ///< 0 = standing still, 1 = full steps.
  double forward_mps = 0.0, lateral_mps = 0.0, yaw_rate_rps = 0.0;
  double tilt_rad = 0.0;  ///< Fall tilt about the robot's y axis (+ = onto its front).
  bool fall_front = true;
  double neck_yaw_rad = 0.0;

  [[nodiscard]] bool fallen() const;  ///< Trunk tilted more than 45 degrees.
};

class RobotBehaviour {
 public:
  RobotBehaviour(const RobotConfig& config, std::uint64_t seed);
  void step(double dt_s);
  [[nodiscard]] const RobotState& state() const { return state_; }
  [[nodiscard]] const RobotConfig& config() const { return config_; }

 private:
  /// Runs the current primitive; returns true when it is done.
  bool run(const ActionConfig& a, double dt_s);
  void next_random_action();
  void set_mode(MotionMode m);
  RobotConfig config_;
  RobotState state_;
  std::mt19937_64 rng_;
  std::size_t action_ = 0;
  double action_time_s_ = 0.0;
  double side_done_m_ = 0.0;
  // Random walk: the concrete action it is running and when it ends.
  bool in_random_ = false;
  double random_left_s_ = 0.0;
  ActionConfig random_action_;
  bool random_action_active_ = false;
  double neck_target_rad_ = 0.0;
};

/// Joint angles (indexed like model.joint_names()) for a robot state.
std::vector<double> joint_angles(const RobotModel& model, const RobotState& s);

}  // namespace twinsight::sim
