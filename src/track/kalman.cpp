#include "twinsight/track/kalman.hpp"

#include <Eigen/LU>

namespace twinsight::track {

ConstantAccelerationKalman::Covariance ConstantAccelerationKalman::transition(double dt) {
  Covariance f = Covariance::Identity();
  const Eigen::Matrix2d i2 = Eigen::Matrix2d::Identity();
  f.block<2, 2>(0, 2) = dt * i2;
  f.block<2, 2>(0, 4) = 0.5 * dt * dt * i2;
  f.block<2, 2>(2, 4) = dt * i2;
  return f;
}

ConstantAccelerationKalman::Covariance ConstantAccelerationKalman::process_noise(double dt,
                                                                                 double q) {
  const double d2 = dt * dt;
  const double d3 = d2 * dt;
  const double d4 = d3 * dt;
  const double d5 = d4 * dt;
  Eigen::Matrix3d b;
  b << d5 / 20.0, d4 / 8.0, d3 / 6.0, d4 / 8.0, d3 / 3.0, d2 / 2.0, d3 / 6.0, d2 / 2.0, dt;
  Covariance out = Covariance::Zero();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.block<2, 2>(2 * r, 2 * c) = q * b(r, c) * Eigen::Matrix2d::Identity();
    }
  }
  return out;
}

void ConstantAccelerationKalman::init(const Eigen::Vector2d& z, const KalmanNoise& noise) {
  x_.setZero();
  x_.head<2>() = z;
  p_.setZero();
  const double r2 = noise.measurement_noise_px * noise.measurement_noise_px;
  const double v2 = noise.initial_velocity_std_px_s * noise.initial_velocity_std_px_s;
  const double a2 = noise.initial_acceleration_std_px_s2 * noise.initial_acceleration_std_px_s2;
  for (int k = 0; k < 2; ++k) {
    p_(k, k) = r2;
    p_(2 + k, 2 + k) = v2;
    p_(4 + k, 4 + k) = a2;
  }
}

void ConstantAccelerationKalman::predict(double dt, const KalmanNoise& noise) {
  if (dt <= 0.0) return;
  const Covariance f = transition(dt);
  x_ = f * x_;
  p_ = f * p_ * f.transpose() + process_noise(dt, noise.jerk_psd_px2_s5);
}

Eigen::Matrix2d ConstantAccelerationKalman::innovation_covariance(const KalmanNoise& noise) const {
  const double r2 = noise.measurement_noise_px * noise.measurement_noise_px;
  return p_.topLeftCorner<2, 2>() + r2 * Eigen::Matrix2d::Identity();
}

void ConstantAccelerationKalman::update(const Eigen::Vector2d& z, const KalmanNoise& noise) {
  const Eigen::Matrix2d s = innovation_covariance(noise);
  // K = P H^T S^-1, with H = [I2 0 0] so P H^T = P.leftCols<2>().
  const Eigen::Matrix<double, 6, 2> pht = p_.leftCols<2>();
  const Eigen::Matrix<double, 6, 2> k = pht * s.inverse();
  const Eigen::Vector2d y = z - x_.head<2>();
  x_ += k * y;
  // Joseph form for symmetry / positive definiteness.
  Covariance ikh = Covariance::Identity();
  ikh.leftCols<2>() -= k;
  const double r2 = noise.measurement_noise_px * noise.measurement_noise_px;
  p_ = ikh * p_ * ikh.transpose() + r2 * k * k.transpose();
}

}  // namespace twinsight::track
