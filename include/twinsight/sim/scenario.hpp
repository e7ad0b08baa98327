// Scenario description for the synthetic world (config/scenarios/*.yaml):
// camera, lighting, camera effects, scene, network model and robot scripts.
// Plain data with defaults; parse_scenario() reads every key through
// config::Map (range-checked, unknown keys rejected, errors name file and key).
// Thread-compatible.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "twinsight/config/reader.hpp"
#include "twinsight/sim/camera.hpp"
#include "twinsight/sim/camera_motion.hpp"

namespace twinsight::sim {

enum class ActionType : std::uint8_t {
  kStand,     ///< duration_s
  kWalkTo,    ///< x_m, y_m, speed_mps (turns towards the target first)
  kTurn,      ///< heading_deg (absolute, field frame), turning in place
  kSideStep,  ///< distance_m (positive = left), speed_mps
  kKick,      ///< one kick, about 1.2 s
  kFall,      ///< direction front/back, lie_s, then gets up (about 2.5 s)
  kRandom,    ///< random walk (walk/turn/stand/kick/side-step) for duration_s
};

struct ActionConfig {
  ActionType type = ActionType::kStand;
  double duration_s = 1.0;
  double x_m = 0.0, y_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.2;
  double distance_m = 0.5;
  bool fall_front = true;
  double lie_s = 2.0;
};

/// Whose robot it is: a teammate broadcasts its heading, an opponent (the
/// same model with the other team's colour marker on its upper arms) does not.
enum class RobotTeam : std::uint8_t { kOwn, kOpponent };

struct RobotConfig {
  int id = 1;                        ///< Robot id as broadcast (1..99).
  RobotTeam team = RobotTeam::kOwn;
  double x_m = 0.0, y_m = 0.0;       ///< Start position, field frame.
  double heading_rad = 0.0;          ///< Start heading, field frame.
  std::vector<ActionConfig> script;  ///< Run in order; the robot stands afterwards.
  bool loop = false;                 ///< Restart the script when it ends.
  /// Random-walk area (field frame), used by kRandom.
  double area_x_min_m = -4.0, area_x_max_m = 4.0, area_y_min_m = -2.8, area_y_max_m = 2.8;
};

struct LightingConfig {
  double intensity = 1.0;            ///< Overall gain.
  double intensity_variation = 0.0;  ///< Relative amplitude of slow gain changes.
  double variation_period_s = 20.0;
  double color_temperature_k = 5000.0;  ///< Light colour vs. the camera's white balance.
  double color_temperature_variation_k = 0.0;
  double flicker_amplitude = 0.0;        ///< Relative; mains flicker aliased to the frame rate.
  double flicker_hz = 2.3;               ///< Apparent (aliased) flicker frequency.
  int sun_patches = 0;                   ///< Bright window patches on the floor.
  double sun_strength = 0.5;             ///< Relative brightening inside a patch.
  double sun_variation_period_s = 15.0;  ///< Clouds: patch strength varies with this period.
  double light_azimuth_deg = 40.0;       ///< Key light direction (shading and shadows).
  double light_elevation_deg = 60.0;
};

struct EffectsConfig {
  double noise_sigma = 3.0;       ///< Sensor noise, grey levels (8 bit).
  double blur_sigma_px = 0.7;     ///< Optics blur.
  double motion_blur_prob = 0.0;  ///< Share of frames with camera-shake blur.
  double motion_blur_px = 6.0;    ///< Maximal shake blur length.
  int jpeg_quality = 0;           ///< 0 = off, else JPEG encode/decode at this quality.
  double exposure_gain = 1.0;     ///< Static exposure factor.
  double vignetting = 0.25;       ///< Relative brightness loss in the image corners.
};

struct RefereeConfig {
  bool enabled = false;
  std::vector<double> path_m;  ///< x0, y0, x1, y1, ... (field frame)
  double start_s = 0.0;        ///< When the referee starts walking the path.
  double speed_mps = 1.0;
  double pause_s = 0.0;  ///< Pause at every intermediate waypoint.
};

struct SceneConfig {
  double field_length_m = 9.0, field_width_m = 6.0, border_m = 1.0;
  double grass_hue_shift = 0.0;  ///< Shifts the carpet colour (-1..1).
  double grass_saturation = 1.0;  ///< Carpet chroma around its grey level (1 = as modelled).
  double carpet_texture = 1.0;    ///< Amplitude of grain and blotches (1 = as modelled).
  double carpet_wear = 1.0;       ///< Amplitude of the large-scale wear pattern.
  double line_width_m = 0.05;     ///< Field line width.
  /// Opponents' colour marker (upper arms), linear RGB 0..1.
  std::vector<double> opponent_marker_rgb{0.85, 0.1, 0.1};
  bool goals = true;
  bool ball = true;
  double ball_x_m = 0.5, ball_y_m = 0.3;
  /// Rolling ball (sim/ball.hpp): initial velocity, deceleration, kicks as
  /// t_s, vx_mps, vy_mps triples. All zero / empty = a static ball.
  double ball_vx_mps = 0.0, ball_vy_mps = 0.0;
  double ball_friction_mps2 = 0.35;
  std::vector<double> ball_kicks;
  int people = 4;  ///< Off-field spectators.
  int tables = 2;
  bool walls = true;
  RefereeConfig referee;
};

/// A scripted broadcast outage (network.outages[i]): every message of the listed robots
/// (all robots when empty) sent in [start_s, start_s + duration_s) after the scenario start
/// is lost.
struct ScriptedOutage {
  double start_s = 0.0;
  double duration_s = 0.0;
  std::vector<int> robot_ids;  ///< Empty: all robots.
};

/// Latency jitter model (network.jitter_distribution).
enum class JitterDistribution : std::uint8_t {
  kHalfNormal,  ///< latency_ms + |N(0, 1)| * jitter_ms (default: a tail towards late packets).
  kUniform,     ///< Uniform in [latency_ms - jitter_ms, latency_ms + jitter_ms], clamped >= 0.
};

struct NetworkConfig {
  double rate_hz = 30.0;
  double latency_ms = 12.0, jitter_ms = 6.0;
  JitterDistribution jitter_distribution = JitterDistribution::kHalfNormal;
  std::vector<ScriptedOutage> outages;  ///< Scripted outages on top of the Poisson ones.
  double loss_prob = 0.02;           ///< Gilbert-Elliott good-state loss.
  double burst_enter_prob = 0.01;    ///< Per message: good -> bad.
  double burst_exit_prob = 0.25;     ///< Per message: bad -> good.
  double burst_loss_prob = 0.8;      ///< Loss in the bad state.
  double outage_rate_per_min = 0.0;  ///< Poisson rate of outages (all messages of a robot lost).
  double outage_min_s = 2.0, outage_max_s = 6.0;
  double clock_offset_max_ms = 800.0;  ///< Sender clock offset, uniform +-.
  double heading_noise_deg = 3.0;      ///< Magnetometer white noise.
  double heading_bias_max_deg = 4.0;   ///< Per-robot constant bias, uniform +-.
  double disturbance_deg = 6.0;        ///< Position-dependent magnetic disturbance amplitude.
  double disturbance_scale_m = 2.0;
  /// The NimbRo udp_sender's per-topic `rate` (Hz): a message sent sooner than
  /// 1 / sender_rate_limit_hz after the last one it sent is not sent. 0 = off (the default).
  double sender_rate_limit_hz = 0.0;
};

enum class ScenarioUse : std::uint8_t { kTrain, kEval };

struct Scenario {
  std::string name;
  std::string file;
  ScenarioUse use = ScenarioUse::kEval;
  double duration_s = 10.0;
  double fps = 30.0;
  std::uint64_t seed = 1;
  CameraIntrinsics intrinsics;
  ObserverPose observer;
  CameraMotionConfig camera_motion;  ///< Disabled unless the scenario has camera_motion.
  LightingConfig lighting;
  EffectsConfig effects;
  SceneConfig scene;
  NetworkConfig network;
  std::vector<RobotConfig> robots;

  [[nodiscard]] int frame_count() const;
};

/// Parses a scenario mapping; throws config::ConfigError naming file and key.
Scenario parse_scenario(const config::Map& m);
/// Loads and parses a file; `name` defaults to the file's stem.
Scenario load_scenario(const std::string& path);
/// The scenario files in config/scenarios/ (source tree or installed), sorted.
std::vector<std::string> scenario_files();

}  // namespace twinsight::sim
