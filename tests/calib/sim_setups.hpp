// Camera set-ups of the calibration tests: known intrinsics (the sim's pinhole + rational
// distortion) and known field poses, drawn from a seed around three nominal cameras.
// Development seeds and test seeds are listed in docs/calibration.md.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

#include "twinsight/core/angle.hpp"
#include "twinsight/sim/scenario.hpp"

namespace twinsight::calib::test {

/// A nominal camera: height, pitch, horizontal field of view.
struct Setup {
  double height_m;
  double pitch_deg;
  double hfov_deg;
};

inline constexpr Setup kSetups[] = {{0.6, 8.0, 110.0}, {1.0, 20.0, 90.0}, {1.5, 32.0, 70.0}};

/// Intrinsics of a width x height camera with the nominal fov, the principal point and
/// distortion drawn from `seed` in the ranges of the randomized scenarios.
inline sim::CameraIntrinsics draw_intrinsics(const Setup& s, std::uint64_t seed, int width = 640,
                                             int height = 360) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  sim::CameraIntrinsics k;
  k.width_px = width;
  k.height_px = height;
  const double scale = width / 1280.0;
  k.fx_px = width / 2.0 / std::tan(deg_to_rad(s.hfov_deg) / 2.0) * (0.98 + 0.04 * u(rng));
  k.fy_px = k.fx_px * (0.995 + 0.01 * u(rng));
  k.cx_px = width / 2.0 + 12.0 * scale * (u(rng) - 0.5);
  k.cy_px = height / 2.0 + 12.0 * scale * (u(rng) - 0.5);
  k.distortion = {0.06 * (u(rng) - 0.5), -0.002, 0.0004, -0.0003, 0.0, 0.12 * u(rng), 0.004, 0.0};
  return k;
}

/// An empty field seen by the set-up's camera (no robots, people or referee): position
/// behind the field centre, yaw, roll, light, carpet and line width drawn from `seed`.
inline sim::Scenario draw_field_scenario(const Setup& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  sim::Scenario sc;
  sc.name = "calib_field";
  sc.duration_s = 1.0 / sc.fps;
  sc.seed = seed;
  sc.intrinsics = draw_intrinsics(s, seed, 1280, 720);
  const double axis = u(rng) < 0.5 ? 0.0 : kPi;  // looking along +x or -x
  sc.observer.x_m = -std::cos(axis) * (2.0 + 2.5 * u(rng));
  sc.observer.y_m = 1.6 * (u(rng) - 0.5);
  sc.observer.heading_rad = wrap_angle(axis + deg_to_rad(16.0 * (u(rng) - 0.5)));
  sc.observer.cam_height_m = s.height_m;
  sc.observer.cam_pitch_rad = deg_to_rad(s.pitch_deg);
  sc.observer.cam_roll_rad = deg_to_rad(6.0 * (u(rng) - 0.5));
  sc.lighting.intensity = 0.7 + 0.6 * u(rng);
  sc.scene.line_width_m = 0.04 + 0.08 * u(rng);
  sc.scene.grass_hue_shift = 2.0 * (u(rng) - 0.5);
  sc.scene.people = 0;
  sc.scene.tables = 0;
  sc.scene.referee.enabled = false;
  sc.effects.noise_sigma = 1.0 + 4.0 * u(rng);
  return sc;
}

}  // namespace twinsight::calib::test
