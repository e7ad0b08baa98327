// The rolling ball of the synthetic world: an initial velocity and scripted
// kicks (at t_s the ball gets velocity vx, vy), rolling friction (constant
// deceleration) and bounces off the carpet edge. With no velocity and no
// kicks the ball stays exactly at its start position (existing scenarios
// render unchanged). Deterministic, fixed steps of 1/fps; thread-compatible.
#pragma once
#include <Eigen/Geometry>
#include <vector>

namespace twinsight::sim {

struct BallMotionConfig {
  double x_m = 0.5, y_m = 0.3;        ///< Start position, field frame.
  double vx_mps = 0.0, vy_mps = 0.0;  ///< Initial velocity.
  double friction_mps2 = 0.35;        ///< Rolling deceleration on the carpet.
  double restitution = 0.6;           ///< Speed kept when bouncing off the carpet edge.
  double half_length_m = 5.0;         ///< Carpet half extents (field + border): bounce walls.
  double half_width_m = 4.0;
  std::vector<double> kicks;  ///< t_s, vx_mps, vy_mps triples, ascending t.
  double radius_m = 0.08;
};

struct BallState {
  double x_m = 0.0, y_m = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0;
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();  ///< Rolling, world frame.
};

class BallMotion {
 public:
  explicit BallMotion(const BallMotionConfig& config);
  /// Advances from time `t_s` by `dt_s` (kicks due in (t_s, t_s + dt_s] apply first).
  void step(double t_s, double dt_s);
  [[nodiscard]] const BallState& state() const { return s_; }
  /// False when the ball never moves (no velocity, no kicks).
  [[nodiscard]] bool animated() const { return animated_; }

 private:
  BallMotionConfig cfg_;
  BallState s_;
  std::size_t next_kick_ = 0;
  bool animated_ = false;
};

}  // namespace twinsight::sim
