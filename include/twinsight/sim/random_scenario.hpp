// Randomized scenarios: a whole scenario (camera, lens, light, carpet, robots
// and their scripts, opponents, referee, ball, camera effects, Wi-Fi) drawn
// from documented ranges (docs/sim.md, "Randomized scenarios") by one seed.
//
// The draw writes scenario YAML text and the scenario is parsed from that
// text, so the YAML written beside a sequence renders it again exactly.
// Pure and deterministic by seed; thread-compatible.
#pragma once
#include <cstdint>
#include <string>

#include "twinsight/config/reader.hpp"
#include "twinsight/sim/scenario.hpp"

namespace twinsight::sim {

/// A closed interval [min, max] to draw from uniformly.
struct Range {
  double min = 0.0;
  double max = 0.0;
};

/// The ranges a randomized scenario is drawn from. Defaults are the documented
/// distribution; a scenario file's `random:` block narrows or widens them
/// (each key `[min, max]`, inside the hard limits parse_random_ranges names).
struct RandomRanges {
  double duration_s = 10.0;
  Range camera_height_m{0.6, 1.5};
  Range camera_pitch_deg{8.0, 32.0};
  Range camera_roll_deg{-3.0, 3.0};
  Range horizontal_fov_deg{70.0, 110.0};
  Range distortion_k1{-0.03, 0.03};  ///< Radial k1 of OpenCV's rational model.
  Range light_level{0.5, 1.4};
  Range color_temperature_k{2700.0, 8000.0};
  Range flicker_amplitude{0.0, 0.08};
  Range sun_patches{0.0, 4.0};
  Range grass_hue_shift{-1.0, 1.0};
  Range grass_saturation{0.6, 1.4};
  Range carpet_texture{0.5, 1.8};
  Range carpet_wear{0.0, 2.5};
  Range line_width_m{0.04, 0.12};
  Range robots{1.0, 6.0};     ///< All robots on the field, teammates and opponents.
  Range opponents{0.0, 2.0};  ///< At most robots - 1.
  Range noise_sigma{1.0, 6.0};
  Range motion_blur_prob{0.0, 0.15};
  Range jpeg_quality{65.0, 95.0};  ///< When JPEG is on (half of the draws).
  Range loss_prob{0.0, 0.3};
  Range latency_ms{0.0, 250.0};
  Range outage_s{1.0, 5.0};
  Range clock_offset_ms{0.0, 1000.0};
  /// Share of the draws whose robots send through the NimbRo sender's rate limiter at the
  /// topic's rate (network.sender_rate_limit_hz = rate_hz), [0, 1]. 0 (the default) draws
  /// nothing for it, so every seed's draw is what it was without the key.
  double sender_rate_limit_prob = 0.0;
};

/// Reads a `random:` block (keys as the members above, each `[min, max]`,
/// duration_s and sender_rate_limit_prob numbers); throws config::ConfigError naming file and key.
RandomRanges parse_random_ranges(const config::Map& m);

/// The scenario YAML drawn from `ranges` by `seed` (name "random_<seed>"). The
/// text is a complete scenario file: load_scenario() of it gives the scenario.
std::string draw_random_scenario_yaml(const RandomRanges& ranges, std::uint64_t seed,
                                      ScenarioUse use);

/// A scenario to render and the YAML text that defines it (written beside its sequence).
struct ScenarioSource {
  Scenario scenario;
  std::string yaml;
};

/// One draw: its YAML and parse_scenario() of it (`file` names the draw).
ScenarioSource draw_random_scenario(const RandomRanges& ranges, std::uint64_t seed,
                                    ScenarioUse use);

/// A scenario file with its text; a file with a `random:` block is drawn by `seed`.
ScenarioSource load_scenario_source(const std::string& path, std::uint64_t seed);

/// True when the scenario file holds a `random:` block (a distribution, not a scene).
bool is_random_scenario_file(const std::string& path);

/// A scenario file with a `random:` block: its ranges (and `use`, default eval).
RandomRanges load_random_ranges(const std::string& path, ScenarioUse& use);

}  // namespace twinsight::sim
