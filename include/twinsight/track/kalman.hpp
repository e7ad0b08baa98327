// Constant-acceleration Kalman filter for an image point (docs/tracking.md).
//
// State x = [u v u' v' u'' v'']^T (px, px/s, px/s^2); measurement z = (u, v),
// H = [I2 0 0]. Transition over dT seconds:
//   Phi = [[I, dT I, dT^2/2 I], [0, I, dT I], [0, 0, I]].
// Process noise: continuous white-noise jerk of power spectral density q
// (px^2/s^5) per axis, discretised exactly:
//   Q = q [[dT^5/20, dT^4/8, dT^3/6], [dT^4/8, dT^3/3, dT^2/2], [dT^3/6, dT^2/2, dT]] (x) I2.
// Measurement noise R = sigma^2 I2 (sigma in px).
// Plain value type; pure and thread-compatible.
#pragma once
#include <Eigen/Core>

namespace twinsight::track {

struct KalmanNoise {
  double jerk_psd_px2_s5 = 2.0e4;          ///< q: white-jerk spectral density.
  double measurement_noise_px = 4.0;       ///< sigma of the box-centre measurement.
  double initial_velocity_std_px_s = 150.0;
  double initial_acceleration_std_px_s2 = 300.0;
};

class ConstantAccelerationKalman {
 public:
  using State = Eigen::Matrix<double, 6, 1>;
  using Covariance = Eigen::Matrix<double, 6, 6>;

  /// Starts at position z with zero velocity / acceleration.
  void init(const Eigen::Vector2d& z_px, const KalmanNoise& noise);
  /// Propagates by dt_s >= 0 seconds (0 is a no-op).
  void predict(double dt_s, const KalmanNoise& noise);
  /// Fuses a measured position.
  void update(const Eigen::Vector2d& z_px, const KalmanNoise& noise);

  [[nodiscard]] const State& state() const { return x_; }
  [[nodiscard]] const Covariance& covariance() const { return p_; }
  [[nodiscard]] Eigen::Vector2d position_px() const { return x_.head<2>(); }
  [[nodiscard]] Eigen::Vector2d velocity_px_s() const { return x_.segment<2>(2); }
  /// Innovation covariance H P H^T + R of the current (predicted) state.
  [[nodiscard]] Eigen::Matrix2d innovation_covariance(const KalmanNoise& noise) const;

  static Covariance transition(double dt_s);
  static Covariance process_noise(double dt_s, double jerk_psd_px2_s5);

 private:
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
};

}  // namespace twinsight::track
