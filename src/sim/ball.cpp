#include "twinsight/sim/ball.hpp"

#include <algorithm>
#include <cmath>

namespace twinsight::sim {

BallMotion::BallMotion(const BallMotionConfig& config) : cfg_(config) {
  s_.x_m = cfg_.x_m;
  s_.y_m = cfg_.y_m;
  s_.vx_mps = cfg_.vx_mps;
  s_.vy_mps = cfg_.vy_mps;
  animated_ = cfg_.vx_mps != 0.0 || cfg_.vy_mps != 0.0 || cfg_.kicks.size() >= 3;
}

void BallMotion::step(double t_s, double dt_s) {
  if (!animated_) return;
  const double t1 = t_s + dt_s;
  while (next_kick_ + 2 < cfg_.kicks.size() && cfg_.kicks[next_kick_] <= t1 + 1e-9) {
    s_.vx_mps = cfg_.kicks[next_kick_ + 1];
    s_.vy_mps = cfg_.kicks[next_kick_ + 2];
    next_kick_ += 3;
  }
  const double speed = std::hypot(s_.vx_mps, s_.vy_mps);
  if (speed <= 0.0) return;
  // Constant deceleration; the ball stops within the step if it would reverse.
  const double new_speed = std::max(0.0, speed - cfg_.friction_mps2 * dt_s);
  const double dist = 0.5 * (speed + new_speed) * dt_s;
  const double ux = s_.vx_mps / speed, uy = s_.vy_mps / speed;
  s_.x_m += ux * dist;
  s_.y_m += uy * dist;
  s_.vx_mps = ux * new_speed;
  s_.vy_mps = uy * new_speed;
  // Rolling without slipping: rotate about the horizontal axis normal to the motion.
  const Eigen::Vector3f axis(static_cast<float>(-uy), static_cast<float>(ux), 0.0F);
  s_.orientation =
      (Eigen::Quaternionf(Eigen::AngleAxisf(static_cast<float>(dist / cfg_.radius_m), axis)) *
       s_.orientation)
          .normalized();
  // Bounce off the carpet edge.
  const double lx = cfg_.half_length_m - cfg_.radius_m, ly = cfg_.half_width_m - cfg_.radius_m;
  if (std::abs(s_.x_m) > lx) {
    s_.x_m = std::copysign(2.0 * lx - std::abs(s_.x_m), s_.x_m);
    s_.vx_mps = -s_.vx_mps * cfg_.restitution;
    s_.vy_mps *= cfg_.restitution;
  }
  if (std::abs(s_.y_m) > ly) {
    s_.y_m = std::copysign(2.0 * ly - std::abs(s_.y_m), s_.y_m);
    s_.vy_mps = -s_.vy_mps * cfg_.restitution;
    s_.vx_mps *= cfg_.restitution;
  }
}

}  // namespace twinsight::sim
