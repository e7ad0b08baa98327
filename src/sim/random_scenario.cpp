#include "twinsight/sim/random_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "twinsight/core/angle.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::sim {
namespace {

/// Formats a drawn value with at most `decimals` decimals (the text is the value).
std::string num(double v, int decimals = 3) {
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  if (r == 0.0) r = 0.0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", 12, r);
  return buf;
}

/// The draw's random source: one stream per part of the scenario.
class Draw {
 public:
  Draw(std::uint64_t seed, std::uint64_t part) : rng_(derive_seed(seed, 100 + part, 0)) {}
  double uniform(const Range& r) {
    return std::uniform_real_distribution<double>(r.min, r.max)(rng_);
  }
  double uniform(double a, double b) { return uniform(Range{a, b}); }
  int integer(const Range& r) {
    const auto lo = static_cast<int>(std::ceil(r.min)), hi = static_cast<int>(std::floor(r.max));
    return std::uniform_int_distribution<int>(lo, std::max(lo, hi))(rng_);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

/// Where the camera stands and looks: one of the field's axes (so an
/// axis-aligned play area lies in front of it), plus a little yaw.
struct View {
  double x_m = 0.0, y_m = 0.0;
  double axis_rad = 0.0;  ///< 0, pi/2, pi or -pi/2.
  double half_fov_rad = 0.8;
  /// Camera-local (forward, left) to field coordinates.
  [[nodiscard]] std::pair<double, double> to_field(double fwd_m, double left_m) const {
    const double c = std::cos(axis_rad), s = std::sin(axis_rad);
    return {x_m + c * fwd_m - s * left_m, y_m + s * fwd_m + c * left_m};
  }
  /// The play area in front of the camera: forward [1.4, 5.2] m, lateral within the view at 3 m.
  [[nodiscard]] std::string area_text() const {
    const double lat = std::clamp(std::tan(half_fov_rad - deg_to_rad(12.0)) * 3.0, 0.8, 2.6);
    const auto a = to_field(1.4, -lat), b = to_field(5.2, lat);
    std::ostringstream s;
    s << '[' << num(std::min(a.first, b.first), 2) << ", " << num(std::max(a.first, b.first), 2)
      << ", " << num(std::min(a.second, b.second), 2) << ", "
      << num(std::max(a.second, b.second), 2) << ']';
    return s.str();
  }
};

std::string camera_text(const RandomRanges& R, Draw& d, View& view) {
  const int w = 1280, h = 720;
  const double hfov = deg_to_rad(d.uniform(R.horizontal_fov_deg));
  const double fx = (w / 2.0) / std::tan(hfov / 2.0);
  view.half_fov_rad = hfov / 2.0;
  static constexpr double kAxes[] = {0.0, kPi / 2, kPi, -kPi / 2};
  view.axis_rad = kAxes[d.integer(Range{0, 3})];
  // Distance of the camera behind the field centre along its axis, and a side offset.
  const bool along_length = std::abs(std::cos(view.axis_rad)) > 0.5;
  const double behind = along_length ? d.uniform(2.0, 4.6) : d.uniform(2.4, 3.6);
  const auto p = view.to_field(-behind, d.uniform(-0.8, 0.8));
  view.x_m = p.first;
  view.y_m = p.second;
  const double yaw = rad_to_deg(view.axis_rad) + d.uniform(-8.0, 8.0);
  std::ostringstream s;
  s << "camera: {width_px: " << w << ", height_px: " << h << ", fx_px: " << num(fx, 1)
    << ", fy_px: " << num(fx, 1) << ", cx_px: " << num(w / 2.0 + d.uniform(-6, 6), 1)
    << ", cy_px: " << num(h / 2.0 + d.uniform(-6, 6), 1) << ", distortion: ["
    << num(d.uniform(R.distortion_k1), 4) << ", -0.002, 0.0004, -0.0003, 0, "
    << num(d.uniform(0.0, 0.12), 3) << ", 0.004, 0]"
    << ", x_m: " << num(view.x_m, 2) << ", y_m: " << num(view.y_m, 2)
    << ", heading_deg: " << num(yaw, 1) << ", height_m: " << num(d.uniform(R.camera_height_m), 3)
    << ", pitch_deg: " << num(d.uniform(R.camera_pitch_deg), 1)
    << ", roll_deg: " << num(d.uniform(R.camera_roll_deg), 2) << "}\n";
  return s.str();
}

std::string lighting_text(const RandomRanges& R, Draw& d) {
  std::ostringstream s;
  const bool flicker = d.chance(0.3);
  s << "lighting: {intensity: " << num(d.uniform(R.light_level))
    << ", intensity_variation: " << num(d.uniform(0.0, 0.15))
    << ", variation_period_s: " << num(d.uniform(4.0, 20.0), 1)
    << ", color_temperature_k: " << num(d.uniform(R.color_temperature_k), 0)
    << ", color_temperature_variation_k: " << num(d.uniform(0.0, 800.0), 0)
    << ", flicker_amplitude: " << num(flicker ? d.uniform(R.flicker_amplitude) : 0.0)
    << ", flicker_hz: " << num(d.uniform(1.0, 8.0), 2)
    << ", sun_patches: " << d.integer(R.sun_patches)
    << ", sun_strength: " << num(d.uniform(0.2, 0.9))
    << ", light_azimuth_deg: " << num(d.uniform(-180.0, 180.0), 1)
    << ", light_elevation_deg: " << num(d.uniform(25.0, 85.0), 1) << "}\n";
  return s.str();
}

std::string effects_text(const RandomRanges& R, Draw& d) {
  std::ostringstream s;
  const int jpeg = d.chance(0.5) ? d.integer(R.jpeg_quality) : 0;
  s << "effects: {noise_sigma: " << num(d.uniform(R.noise_sigma), 2)
    << ", blur_sigma_px: " << num(d.uniform(0.3, 1.2), 2)
    << ", motion_blur_prob: " << num(d.uniform(R.motion_blur_prob))
    << ", motion_blur_px: " << num(d.uniform(3.0, 10.0), 1) << ", jpeg_quality: " << jpeg
    << ", exposure_gain: " << num(d.uniform(0.85, 1.15))
    << ", vignetting: " << num(d.uniform(0.05, 0.4)) << "}\n";
  return s.str();
}

std::string scene_text(const RandomRanges& R, Draw& d, const View& view) {
  static const char* kMarkers[] = {"[0.85, 0.1, 0.1]", "[0.1, 0.25, 0.85]", "[0.8, 0.1, 0.7]",
                                   "[0.1, 0.7, 0.8]"};
  std::ostringstream s;
  s << "scene:\n"
    << "  grass_hue_shift: " << num(d.uniform(R.grass_hue_shift)) << "\n"
    << "  grass_saturation: " << num(d.uniform(R.grass_saturation)) << "\n"
    << "  carpet_texture: " << num(d.uniform(R.carpet_texture)) << "\n"
    << "  carpet_wear: " << num(d.uniform(R.carpet_wear)) << "\n"
    << "  line_width_m: " << num(d.uniform(R.line_width_m)) << "\n"
    << "  opponent_marker_rgb: " << kMarkers[d.integer(Range{0, 3})] << "\n"
    << "  people: " << d.integer(Range{0, 8}) << "\n"
    << "  tables: " << d.integer(Range{0, 3}) << "\n";
  const bool ball = d.chance(0.85);
  const auto b = view.to_field(d.uniform(1.5, 4.5), d.uniform(-1.0, 1.0));
  s << "  ball: " << (ball ? "true" : "false") << "\n"
    << "  ball_x_m: " << num(b.first, 2) << "\n  ball_y_m: " << num(b.second, 2) << "\n";
  if (ball && d.chance(0.5)) {
    s << "  ball_kicks: [" << num(d.uniform(0.5, 4.0), 2) << ", " << num(d.uniform(-1.5, 1.5), 2)
      << ", " << num(d.uniform(-1.5, 1.5), 2) << "]\n";
  }
  if (d.chance(0.4)) {  // the referee crosses in front of the play
    const double fwd = d.uniform(1.2, 3.5), lat = d.chance(0.5) ? 3.5 : -3.5;
    const auto p0 = view.to_field(fwd, lat);
    const auto p1 = view.to_field(fwd + d.uniform(-0.5, 0.5), d.uniform(-0.8, 0.8));
    const auto p2 = view.to_field(fwd + d.uniform(-0.5, 0.5), -lat);
    s << "  referee: {enabled: true, path_m: [" << num(p0.first, 2) << ", " << num(p0.second, 2)
      << ", " << num(p1.first, 2) << ", " << num(p1.second, 2) << ", " << num(p2.first, 2) << ", "
      << num(p2.second, 2) << "], start_s: " << num(d.uniform(0.0, 5.0), 2)
      << ", speed_mps: " << num(d.uniform(0.6, 1.3), 2)
      << ", pause_s: " << num(d.uniform(0.0, 3.0), 2) << "}\n";
  }
  return s.str();
}

std::string network_text(const RandomRanges& R, Draw& d, const std::vector<int>& team) {
  std::ostringstream s;
  s << "network:\n"
    << "  latency_ms: " << num(d.uniform(R.latency_ms), 1) << "\n"
    << "  jitter_ms: " << num(d.uniform(0.0, 40.0), 1) << "\n"
    << "  loss_prob: " << num(d.uniform(R.loss_prob)) << "\n"
    << "  burst_enter_prob: " << num(d.uniform(0.0, 0.03)) << "\n"
    << "  outage_rate_per_min: " << num(d.uniform(0.0, 1.0)) << "\n"
    << "  outage_min_s: " << num(R.outage_s.min, 2) << "\n"
    << "  outage_max_s: " << num(R.outage_s.max, 2) << "\n"
    << "  clock_offset_max_ms: " << num(d.uniform(R.clock_offset_ms), 0) << "\n"
    << "  heading_noise_deg: " << num(d.uniform(1.0, 5.0), 2) << "\n"
    << "  heading_bias_max_deg: " << num(d.uniform(0.0, 6.0), 2) << "\n"
    << "  disturbance_deg: " << num(d.uniform(0.0, 10.0), 2) << "\n";
  if (!team.empty() && d.chance(0.3)) {  // a shared or single-robot outage
    const bool all = d.chance(0.5);
    s << "  outages:\n    - {start_s: " << num(d.uniform(1.0, 7.0), 2)
      << ", duration_s: " << num(d.uniform(R.outage_s), 2) << ", robot_ids: [";
    if (!all) s << team[static_cast<std::size_t>(d.integer(Range{0, double(team.size() - 1)}))];
    s << "]}\n";
  }
  // Last draw of the network stream, and only when asked for: the draws above stay as they
  // were without the key.
  if (R.sender_rate_limit_prob > 0.0 && d.chance(R.sender_rate_limit_prob)) {
    s << "  sender_rate_limit_hz: " << num(NetworkConfig{}.rate_hz) << "\n";
  }
  return s.str();
}

/// One robot's script: a behaviour drawn from the menu of docs/sim.md.
std::string script_text(Draw& d, const View& view, double duration_s) {
  auto pt = [&](double f0, double f1) {
    const auto p = view.to_field(d.uniform(f0, f1), d.uniform(-1.6, 1.6));
    return "x_m: " + num(p.first, 2) + ", y_m: " + num(p.second, 2);
  };
  const std::string rest =
      "      - {action: random, duration_s: " + num(duration_s + 30, 0) + "}\n";
  const double u = d.uniform(0.0, 1.0);
  std::ostringstream s;
  s << "    script:\n";
  if (u < 0.4) {
    // random walk only
  } else if (u < 0.6) {
    s << "      - {action: walk_to, " << pt(1.5, 5.0)
      << ", speed_mps: " << num(d.uniform(0.15, 0.3), 2) << "}\n"
      << "      - {action: turn, heading_deg: " << num(d.uniform(-180, 180), 0) << "}\n"
      << "      - {action: walk_to, " << pt(1.5, 5.0)
      << ", speed_mps: " << num(d.uniform(0.15, 0.3), 2) << "}\n";
  } else if (u < 0.72) {
    s << "      - {action: random, duration_s: " << num(d.uniform(0.5, 4.0), 2) << "}\n"
      << "      - {action: fall, direction: " << (d.chance(0.5) ? "front" : "back")
      << ", lie_s: " << num(d.uniform(1.0, 3.0), 2) << "}\n";
  } else if (u < 0.84) {
    s << "      - {action: kick}\n      - {action: side_step, distance_m: "
      << num(d.uniform(-0.6, 0.6), 2)
      << ", speed_mps: 0.1}\n      - {action: turn, heading_deg: " << num(d.uniform(-180, 180), 0)
      << "}\n";
  } else {  // leave the view sideways and come back
    const auto out = view.to_field(d.uniform(2.0, 4.0), (d.chance(0.5) ? 1 : -1) * 4.0);
    s << "      - {action: walk_to, x_m: " << num(out.first, 2) << ", y_m: " << num(out.second, 2)
      << ", speed_mps: 0.3}\n      - {action: stand, duration_s: " << num(d.uniform(0.5, 2.0), 2)
      << "}\n      - {action: walk_to, " << pt(2.0, 4.0) << ", speed_mps: 0.3}\n";
  }
  s << rest;
  return s.str();
}

std::string robots_text(const RandomRanges& R, Draw& d, const View& view, int own, int opponents,
                        const std::vector<int>& own_ids) {
  const int n = own + opponents;
  const std::string area = view.area_text();
  const bool pair = n >= 2 && d.chance(0.3);    // two start side by side, same heading
  const bool group = n >= 3 && d.chance(0.25);  // a group standing close
  std::vector<std::pair<double, double>> starts;
  std::ostringstream s;
  s << "robots:\n";
  const double heading0 = d.uniform(-180.0, 180.0);
  for (int i = 0; i < n; ++i) {
    double fwd = 0, lat = 0;
    for (int attempt = 0; attempt < 50; ++attempt) {
      fwd = d.uniform(1.6, 5.0);
      lat = d.uniform(-1.5, 1.5);
      if (pair && i == 1) {
        fwd = starts[0].first;
        lat = starts[0].second + d.uniform(0.35, 0.6);
      } else if (group && i > 0 && i < 3) {
        fwd = starts[0].first + d.uniform(-0.6, 0.6);
        lat = starts[0].second + d.uniform(-0.6, 0.6);
      }
      bool clear = true;
      for (const auto& q : starts) clear = clear && std::hypot(q.first - fwd, q.second - lat) > 0.4;
      if (clear) break;
    }
    starts.emplace_back(fwd, lat);
    const auto p = view.to_field(fwd, lat);
    const bool opp = i >= own;
    const int id = opp ? 11 + (i - own) : own_ids[static_cast<std::size_t>(i)];
    const double heading = pair && i <= 1 ? heading0 : d.uniform(-180.0, 180.0);
    s << "  - id: " << id << "\n    team: " << (opp ? "opponent" : "own")
      << "\n    x_m: " << num(p.first, 2) << "\n    y_m: " << num(p.second, 2)
      << "\n    heading_deg: " << num(heading, 0) << "\n    area_m: " << area << "\n";
    if (pair && i <= 1) {
      const auto t = view.to_field(fwd + d.uniform(-1.0, 1.0), lat + d.uniform(-0.3, 0.3));
      s << "    script:\n      - {action: walk_to, x_m: " << num(t.first, 2)
        << ", y_m: " << num(t.second + (i == 1 ? 0.45 : 0.0), 2) << ", speed_mps: 0.2}\n"
        << "      - {action: random, duration_s: " << num(R.duration_s + 30, 0) << "}\n";
    } else if (group && i > 0 && i < 3) {
      s << "    script:\n      - {action: stand, duration_s: " << num(d.uniform(2.0, 5.0), 2)
        << "}\n      - {action: random, duration_s: " << num(R.duration_s + 30, 0) << "}\n";
    } else {
      s << script_text(d, view, R.duration_s);
    }
  }
  return s.str();
}

Range read_range(const config::Map& m, const std::string& key, Range r, double lo, double hi) {
  std::vector<double> v{r.min, r.max};
  m.read(key, v, 2, lo, hi);
  if (v[0] > v[1]) m.fail(key, "[min, max] with min <= max");
  return {v[0], v[1]};
}

/// One key of a `random:` block: its member and the hard limits of its range.
struct RangeKey {
  const char* key;
  Range RandomRanges::*member;
  double lo, hi;
};

constexpr RangeKey kRangeKeys[] = {
    {"camera_height_m", &RandomRanges::camera_height_m, 0.3, 2.5},
    {"camera_pitch_deg", &RandomRanges::camera_pitch_deg, 0.0, 50.0},
    {"camera_roll_deg", &RandomRanges::camera_roll_deg, -10.0, 10.0},
    {"horizontal_fov_deg", &RandomRanges::horizontal_fov_deg, 40.0, 130.0},
    {"distortion_k1", &RandomRanges::distortion_k1, -0.2, 0.2},
    {"light_level", &RandomRanges::light_level, 0.2, 2.5},
    {"color_temperature_k", &RandomRanges::color_temperature_k, 2000.0, 12000.0},
    {"flicker_amplitude", &RandomRanges::flicker_amplitude, 0.0, 0.5},
    {"sun_patches", &RandomRanges::sun_patches, 0.0, 8.0},
    {"grass_hue_shift", &RandomRanges::grass_hue_shift, -1.0, 1.0},
    {"grass_saturation", &RandomRanges::grass_saturation, 0.0, 2.0},
    {"carpet_texture", &RandomRanges::carpet_texture, 0.0, 3.0},
    {"carpet_wear", &RandomRanges::carpet_wear, 0.0, 3.0},
    {"line_width_m", &RandomRanges::line_width_m, 0.01, 0.2},
    {"robots", &RandomRanges::robots, 1.0, 6.0},
    {"opponents", &RandomRanges::opponents, 0.0, 5.0},
    {"noise_sigma", &RandomRanges::noise_sigma, 0.0, 40.0},
    {"motion_blur_prob", &RandomRanges::motion_blur_prob, 0.0, 1.0},
    {"jpeg_quality", &RandomRanges::jpeg_quality, 1.0, 100.0},
    {"loss_prob", &RandomRanges::loss_prob, 0.0, 1.0},
    {"latency_ms", &RandomRanges::latency_ms, 0.0, 2000.0},
    {"outage_s", &RandomRanges::outage_s, 0.0, 600.0},
    {"clock_offset_ms", &RandomRanges::clock_offset_ms, 0.0, 1e7},
};

}  // namespace

RandomRanges parse_random_ranges(const config::Map& m) {
  RandomRanges r;
  m.read("duration_s", r.duration_s, 1.0, 600.0);
  m.read("sender_rate_limit_prob", r.sender_rate_limit_prob, 0.0, 1.0);
  for (const RangeKey& k : kRangeKeys) r.*k.member = read_range(m, k.key, r.*k.member, k.lo, k.hi);
  m.finish();
  return r;
}

std::string draw_random_scenario_yaml(const RandomRanges& R, std::uint64_t seed, ScenarioUse use) {
  Draw cam(seed, 0), light(seed, 1), fx(seed, 2), scene(seed, 3), net(seed, 4), bots(seed, 5);
  View view;
  const std::string camera = camera_text(R, cam, view);
  const int n = bots.integer(R.robots);
  const int opponents = n >= 2 ? std::min(n - 1, bots.integer(R.opponents)) : 0;
  const int own = n - opponents;
  std::vector<int> ids{1, 2, 3, 4, 5, 6};
  std::shuffle(ids.begin(), ids.end(), bots.rng());
  std::vector<int> own_ids(ids.begin(), ids.begin() + own);
  std::sort(own_ids.begin(), own_ids.end());
  std::ostringstream s;
  s << "# Drawn by twinsight sim --random --seed " << seed
    << " (docs/sim.md, Randomized scenarios).\n"
    << "name: random_" << seed << "\nuse: " << (use == ScenarioUse::kTrain ? "train" : "eval")
    << "\nduration_s: " << num(R.duration_s, 2) << "\nfps: 30\nseed: " << seed << "\n"
    << camera << lighting_text(R, light) << effects_text(R, fx) << scene_text(R, scene, view)
    << network_text(R, net, own_ids) << robots_text(R, bots, view, own, opponents, own_ids);
  return s.str();
}

ScenarioSource draw_random_scenario(const RandomRanges& ranges, std::uint64_t seed,
                                    ScenarioUse use) {
  const std::string name = "random_" + std::to_string(seed);
  ScenarioSource out;
  out.yaml = draw_random_scenario_yaml(ranges, seed, use);
  out.scenario = parse_scenario(config::Map::load_string(out.yaml, name + ".yaml"));
  out.scenario.file = name + ".yaml";
  return out;
}

ScenarioSource load_scenario_source(const std::string& path, std::uint64_t seed) {
  if (is_random_scenario_file(path)) {
    ScenarioUse use = ScenarioUse::kEval;
    const RandomRanges ranges = load_random_ranges(path, use);
    return draw_random_scenario(ranges, seed, use);
  }
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return {load_scenario(path), text.str()};
}

bool is_random_scenario_file(const std::string& path) {
  return config::Map::load_file(path).has("random");
}

RandomRanges load_random_ranges(const std::string& path, ScenarioUse& use) {
  const config::Map m = config::Map::load_file(path);
  std::string name, u = "eval";
  m.read("name", name);
  m.read_choice("use", u, {"train", "eval"});
  use = u == "train" ? ScenarioUse::kTrain : ScenarioUse::kEval;
  const RandomRanges r = parse_random_ranges(m.map("random"));
  m.finish();
  return r;
}

}  // namespace twinsight::sim
