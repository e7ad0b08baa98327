#include "twinsight/track/kalman.hpp"

#include <gtest/gtest.h>

namespace twinsight::track {
namespace {

TEST(Kalman, TransitionIsConstantAcceleration) {
  const auto f = ConstantAccelerationKalman::transition(2.0);
  ConstantAccelerationKalman::State x;
  x << 0, 0, 1, -1, 2, 0.5;
  const ConstantAccelerationKalman::State y = f * x;
  EXPECT_DOUBLE_EQ(y(0), 0 + 1 * 2 + 0.5 * 2 * 4);   // u + u' dT + u'' dT^2 / 2
  EXPECT_DOUBLE_EQ(y(1), 0 - 1 * 2 + 0.5 * 0.5 * 4);
  EXPECT_DOUBLE_EQ(y(2), 1 + 2 * 2);
  EXPECT_DOUBLE_EQ(y(3), -1 + 0.5 * 2);
  EXPECT_DOUBLE_EQ(y(4), 2);
  EXPECT_DOUBLE_EQ(y(5), 0.5);
}

TEST(Kalman, WhiteJerkProcessNoise) {
  const auto q = ConstantAccelerationKalman::process_noise(1.0, 6.0);
  // 6 * [[1/20, 1/8, 1/6], [1/8, 1/3, 1/2], [1/6, 1/2, 1]] per axis, axes uncorrelated.
  EXPECT_DOUBLE_EQ(q(0, 0), 0.3);
  EXPECT_DOUBLE_EQ(q(0, 2), 0.75);
  EXPECT_DOUBLE_EQ(q(0, 4), 1.0);
  EXPECT_DOUBLE_EQ(q(2, 2), 2.0);
  EXPECT_DOUBLE_EQ(q(2, 4), 3.0);
  EXPECT_DOUBLE_EQ(q(4, 4), 6.0);
  EXPECT_DOUBLE_EQ(q(1, 1), 0.3);
  EXPECT_DOUBLE_EQ(q(0, 1), 0.0);
  EXPECT_TRUE(q.isApprox(q.transpose()));
}

TEST(Kalman, PredictUpdateMatchesHandComputation) {
  KalmanNoise n;
  n.jerk_psd_px2_s5 = 0.0;
  n.measurement_noise_px = 2.0;             // R = 4
  n.initial_velocity_std_px_s = 10.0;       // P_vv = 100
  n.initial_acceleration_std_px_s2 = 0.0;   // P_aa = 0
  ConstantAccelerationKalman k;
  k.init({10.0, 20.0}, n);
  k.predict(0.5, n);
  // P_uu = 4 + 0.5^2 * 100 = 29, P_uv' = 0.5 * 100 = 50.
  EXPECT_DOUBLE_EQ(k.covariance()(0, 0), 29.0);
  EXPECT_DOUBLE_EQ(k.covariance()(0, 2), 50.0);
  EXPECT_DOUBLE_EQ(k.covariance()(2, 2), 100.0);
  k.update({12.0, 20.0}, n);
  // S = 33, K = [29, 50, 0] / 33, innovation 2.
  EXPECT_NEAR(k.state()(0), 10.0 + 58.0 / 33.0, 1e-12);
  EXPECT_NEAR(k.state()(1), 20.0, 1e-12);
  EXPECT_NEAR(k.state()(2), 100.0 / 33.0, 1e-12);
  EXPECT_NEAR(k.state()(4), 0.0, 1e-12);
  EXPECT_NEAR(k.covariance()(0, 0), 116.0 / 33.0, 1e-12);
  EXPECT_NEAR(k.covariance()(0, 2), 200.0 / 33.0, 1e-12);
  EXPECT_NEAR(k.covariance()(2, 2), 800.0 / 33.0, 1e-12);
  EXPECT_TRUE(k.covariance().isApprox(k.covariance().transpose()));
}

TEST(Kalman, ZeroStepIsNoOp) {
  KalmanNoise n;
  ConstantAccelerationKalman k;
  k.init({1.0, 2.0}, n);
  const auto p = k.covariance();
  k.predict(0.0, n);
  EXPECT_TRUE(k.covariance().isApprox(p));
}

TEST(Kalman, ConvergesOnAcceleratingTarget) {
  KalmanNoise n;
  n.measurement_noise_px = 1.0;
  ConstantAccelerationKalman k;
  const double dt = 0.04;
  auto truth = [](double t) { return Eigen::Vector2d(5 + 30 * t + 10 * t * t, 100 - 20 * t); };
  k.init(truth(0), n);
  for (int i = 1; i <= 200; ++i) {
    k.predict(dt, n);
    k.update(truth(i * dt), n);
  }
  const double t = 200 * dt;
  EXPECT_NEAR(k.position_px().x(), truth(t).x(), 0.5);
  EXPECT_NEAR(k.velocity_px_s().x(), 30 + 20 * t, 3.0);
  EXPECT_NEAR(k.velocity_px_s().y(), -20, 3.0);
  EXPECT_NEAR(k.state()(4), 20.0, 3.0);
}

}  // namespace
}  // namespace twinsight::track
