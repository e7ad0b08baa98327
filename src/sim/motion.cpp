#include "twinsight/sim/motion.hpp"

#include <algorithm>
#include <cmath>

#include "twinsight/core/angle.hpp"

namespace twinsight::sim {
namespace {

constexpr double kStepHz = 1.8;
constexpr double kTurnRate = 0.9;  // rad/s
constexpr double kKickS = 1.2;
constexpr double kFallS = 0.8;
constexpr double kGetUpS = 2.6;

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

/// Bump: 0 outside [a, b], smooth 1 in the middle.
double bump(double u, double a, double b) {
  if (u <= a || u >= b) return 0.0;
  return std::sin(kPi * (u - a) / (b - a));
}

}  // namespace

bool RobotState::fallen() const { return std::abs(tilt_rad) > kPi / 4.0; }

RobotBehaviour::RobotBehaviour(const RobotConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {
  state_.x_m = config.x_m;
  state_.y_m = config.y_m;
  state_.yaw_rad = wrap_angle(config.heading_rad);
  state_.gait_phase_rad = std::uniform_real_distribution<double>(0.0, kTwoPi)(rng_);
}

void RobotBehaviour::set_mode(MotionMode m) {
  if (state_.mode != m) {
    state_.mode = m;
    state_.mode_time_s = 0.0;
  }
}

void RobotBehaviour::next_random_action() {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ActionConfig a;
  const double r = u(rng_);
  if (r < 0.55) {
    a.type = ActionType::kWalkTo;
    a.x_m = config_.area_x_min_m + u(rng_) * (config_.area_x_max_m - config_.area_x_min_m);
    a.y_m = config_.area_y_min_m + u(rng_) * (config_.area_y_max_m - config_.area_y_min_m);
    a.speed_mps = 0.12 + 0.18 * u(rng_);
  } else if (r < 0.7) {
    a.type = ActionType::kTurn;
    a.heading_rad = wrap_angle(state_.yaw_rad + (u(rng_) - 0.5) * 2.0 * kPi);
  } else if (r < 0.85) {
    a.type = ActionType::kStand;
    a.duration_s = 0.5 + 2.5 * u(rng_);
  } else if (r < 0.93) {
    a.type = ActionType::kSideStep;
    a.distance_m = (u(rng_) - 0.5) * 1.0;
    a.speed_mps = 0.08 + 0.06 * u(rng_);
  } else {
    a.type = ActionType::kKick;
  }
  random_action_ = a;
  random_action_active_ = true;
  action_time_s_ = 0.0;
  side_done_m_ = 0.0;
}

bool RobotBehaviour::run(const ActionConfig& a, double dt) {
  RobotState& s = state_;
  s.forward_mps = s.lateral_mps = s.yaw_rate_rps = 0.0;
  switch (a.type) {
    case ActionType::kStand:
      set_mode(MotionMode::kStand);
      return action_time_s_ >= a.duration_s;
    case ActionType::kWalkTo: {
      const double dx = a.x_m - s.x_m, dy = a.y_m - s.y_m;
      const double dist = std::hypot(dx, dy);
      if (dist < 0.05) return true;
      const double err = wrap_angle(std::atan2(dy, dx) - s.yaw_rad);
      if (std::abs(err) > 0.45 && dist > 0.2) {
        set_mode(MotionMode::kTurn);
        s.yaw_rate_rps = std::copysign(kTurnRate, err);
      } else {
        set_mode(MotionMode::kWalk);
        s.forward_mps = std::min(a.speed_mps, 0.6 * dist + 0.05);
        s.yaw_rate_rps = std::clamp(1.5 * err, -kTurnRate, kTurnRate);
      }
      return false;
    }
    case ActionType::kTurn: {
      const double err = wrap_angle(a.heading_rad - s.yaw_rad);
      if (std::abs(err) < 0.03) return true;
      set_mode(MotionMode::kTurn);
      s.yaw_rate_rps = std::clamp(3.0 * err, -kTurnRate, kTurnRate);
      if (std::abs(s.yaw_rate_rps) < 0.15) s.yaw_rate_rps = std::copysign(0.15, err);
      return false;
    }
    case ActionType::kSideStep: {
      if (std::abs(side_done_m_) >= std::abs(a.distance_m)) return true;
      set_mode(MotionMode::kSideStep);
      s.lateral_mps = std::copysign(a.speed_mps, a.distance_m);
      side_done_m_ += s.lateral_mps * dt;
      return false;
    }
    case ActionType::kKick:
      set_mode(MotionMode::kKick);
      if (s.mode_time_s >= kKickS) {
        set_mode(MotionMode::kStand);
        return true;
      }
      return false;
    case ActionType::kFall:
      s.fall_front = a.fall_front;
      if (s.mode != MotionMode::kFalling && s.mode != MotionMode::kLying &&
          s.mode != MotionMode::kGettingUp) {
        set_mode(MotionMode::kFalling);
      }
      if (s.mode == MotionMode::kFalling && s.mode_time_s >= kFallS) set_mode(MotionMode::kLying);
      if (s.mode == MotionMode::kLying && s.mode_time_s >= a.lie_s)
        set_mode(MotionMode::kGettingUp);
      if (s.mode == MotionMode::kGettingUp && s.mode_time_s >= kGetUpS) {
        set_mode(MotionMode::kStand);
        return true;
      }
      return false;
    case ActionType::kRandom:
      return true;  // handled by step()
  }
  return true;
}

void RobotBehaviour::step(double dt) {
  RobotState& s = state_;
  // Pick the action to run.
  while (true) {
    if (action_ >= config_.script.size()) {
      if (config_.loop && !config_.script.empty()) {
        action_ = 0;
      } else {
        run(ActionConfig{}, dt);  // stand
        break;
      }
    }
    const ActionConfig& a = config_.script[action_];
    if (a.type == ActionType::kRandom) {
      if (!in_random_) {
        in_random_ = true;
        random_left_s_ = a.duration_s;
        random_action_active_ = false;
      }
      if (random_left_s_ <= 0.0 && s.mode != MotionMode::kKick) {
        in_random_ = false;
        ++action_;
        action_time_s_ = 0.0;
        continue;
      }
      if (!random_action_active_) next_random_action();
      random_left_s_ -= dt;
      if (run(random_action_, dt)) random_action_active_ = false;
      action_time_s_ += dt;
      break;
    }
    if (run(a, dt)) {
      ++action_;
      action_time_s_ = 0.0;
      side_done_m_ = 0.0;
      continue;
    }
    action_time_s_ += dt;
    break;
  }
  // Integrate.
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  s.x_m += (c * s.forward_mps - sn * s.lateral_mps) * dt;
  s.y_m += (sn * s.forward_mps + c * s.lateral_mps) * dt;
  s.yaw_rad = wrap_angle(s.yaw_rad + s.yaw_rate_rps * dt);
  s.mode_time_s += dt;
  const bool stepping =
      s.mode == MotionMode::kWalk || s.mode == MotionMode::kTurn || s.mode == MotionMode::kSideStep;
  const double target = stepping ? 1.0 : 0.0;
  s.step_scale += std::clamp(target - s.step_scale, -dt / 0.3, dt / 0.3);
  if (s.step_scale > 0.0)
    s.gait_phase_rad = std::fmod(s.gait_phase_rad + kTwoPi * kStepHz * dt, kTwoPi);
  // Fall tilt.
  const double full = s.fall_front ? kPi / 2.0 : -kPi / 2.0;
  if (s.mode == MotionMode::kFalling) {
    const double u = std::clamp(s.mode_time_s / kFallS, 0.0, 1.0);
    s.tilt_rad = full * u * u;
  } else if (s.mode == MotionMode::kLying) {
    s.tilt_rad = full;
  } else if (s.mode == MotionMode::kGettingUp) {
    s.tilt_rad = full * (1.0 - smooth(s.mode_time_s / kGetUpS));
  } else {
    s.tilt_rad = 0.0;
  }
  // Head: looks around now and then.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (u(rng_) < dt / 2.5) neck_target_rad_ = (u(rng_) - 0.5) * 1.2;
  s.neck_yaw_rad += std::clamp(neck_target_rad_ - s.neck_yaw_rad, -1.5 * dt, 1.5 * dt);
}

std::vector<double> joint_angles(const RobotModel& model, const RobotState& s) {
  std::vector<double> q(model.joint_names().size(), 0.0);
  auto set = [&](const char* name, double v) {
    const int i = model.joint_index(name);
    if (i >= 0) q[static_cast<std::size_t>(i)] = v;
  };
  const double k = s.step_scale;
  const double fwd = std::clamp(s.forward_mps / 0.25, -1.0, 1.0);
  const double lat = std::clamp(s.lateral_mps / 0.12, -1.0, 1.0);
  const double turn = std::clamp(s.yaw_rate_rps / kTurnRate, -1.0, 1.0);
  const double crouch_hip = -0.32, crouch_knee = 0.64;
  for (int leg = 0; leg < 2; ++leg) {
    const char* side = leg == 0 ? "left" : "right";
    const double ph = s.gait_phase_rad + (leg == 0 ? 0.0 : kPi);
    const double swing = std::sin(ph), lift = std::max(0.0, std::cos(ph));
    double hip = crouch_hip - 0.28 * k * fwd * swing;
    double knee = crouch_knee + 0.45 * k * lift;
    double roll =
        0.035 * k * std::sin(s.gait_phase_rad) + 0.12 * k * lat * swing * (leg == 0 ? 1 : -1);
    double yaw = 0.18 * k * turn * swing;
    if (s.mode == MotionMode::kKick && leg == 1) {
      const double u = s.mode_time_s / kKickS;
      hip += 0.35 * bump(u, 0.1, 0.45) - 0.95 * bump(u, 0.4, 0.8);
      knee += 0.9 * bump(u, 0.1, 0.6) - 0.4 * bump(u, 0.5, 0.8);
    }
    if (s.mode == MotionMode::kFalling || s.mode == MotionMode::kLying) {
      const double u = s.mode == MotionMode::kLying ? 1.0 : s.mode_time_s / kFallS;
      hip = crouch_hip * (1.0 - u) - 0.05 * u;
      knee = crouch_knee * (1.0 - u) + 0.15 * u;
    }
    if (s.mode == MotionMode::kGettingUp) {
      const double u = s.mode_time_s / kGetUpS;
      const double b = bump(u, 0.0, 1.0);
      hip = -0.05 + (crouch_hip + 0.05) * smooth(u) - 1.3 * b;
      knee = 0.15 + (crouch_knee - 0.15) * smooth(u) + 1.6 * b;
    }
    const double ankle = -(hip + knee);
    set((std::string(side) + "_hip_pitch").c_str(), hip);
    set((std::string(side) + "_knee_pitch").c_str(), knee);
    set((std::string(side) + "_ankle_pitch").c_str(), ankle);
    set((std::string(side) + "_hip_roll").c_str(), roll);
    set((std::string(side) + "_ankle_roll").c_str(), -roll);
    set((std::string(side) + "_hip_yaw").c_str(), yaw);
  }
  // Arms: swing opposite to the legs.
  for (int arm = 0; arm < 2; ++arm) {
    const char* side = arm == 0 ? "left" : "right";
    const double ph = s.gait_phase_rad + (arm == 0 ? kPi : 0.0);
    double pitch = -0.35 * k * std::max(0.3, std::abs(fwd)) * std::sin(ph);
    double roll = arm == 0 ? 0.12 : -0.12;
    double elbow = -0.45;
    if (s.mode == MotionMode::kFalling || s.mode == MotionMode::kLying) {
      const double u = s.mode == MotionMode::kLying ? 1.0 : s.mode_time_s / kFallS;
      pitch = (s.fall_front ? -1.3 : 1.0) * u;
      elbow = -0.45 - 0.6 * u;
    }
    if (s.mode == MotionMode::kGettingUp) {
      const double u = s.mode_time_s / kGetUpS;
      pitch = (s.fall_front ? -1.3 : 1.0) * (1.0 - smooth(u)) + 0.8 * bump(u, 0.2, 0.8);
      elbow = -1.05 + 0.6 * smooth(u);
    }
    set((std::string(side) + "_shoulder_pitch").c_str(), pitch);
    set((std::string(side) + "_shoulder_roll").c_str(), roll);
    set((std::string(side) + "_elbow_pitch").c_str(), elbow);
  }
  set("neck_yaw", s.neck_yaw_rad);
  set("head_pitch", 0.25);
  return q;
}

}  // namespace twinsight::sim
