#include "twinsight/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "twinsight/core/angle.hpp"
#include "twinsight/core/paths.hpp"

namespace twinsight::sim {
namespace {

void read_deg(const config::Map& m, const std::string& key, double& rad, double min, double max) {
  double deg = rad_to_deg(rad);
  m.read(key, deg, min, max);
  rad = deg_to_rad(deg);
}

ActionConfig parse_action(const config::Map& m) {
  ActionConfig a;
  std::string type = "stand";
  m.read_choice("action", type,
                {"stand", "walk_to", "turn", "side_step", "kick", "fall", "random"});
  if (!m.has("action"))
    m.fail("action", "one of: stand, walk_to, turn, side_step, kick, fall, random");
  if (type == "stand") a.type = ActionType::kStand;
  if (type == "walk_to") a.type = ActionType::kWalkTo;
  if (type == "turn") a.type = ActionType::kTurn;
  if (type == "side_step") a.type = ActionType::kSideStep;
  if (type == "kick") a.type = ActionType::kKick;
  if (type == "fall") a.type = ActionType::kFall;
  if (type == "random") a.type = ActionType::kRandom;
  m.read("duration_s", a.duration_s, 0.0, 3600.0);
  m.read("x_m", a.x_m, -20.0, 20.0);
  m.read("y_m", a.y_m, -20.0, 20.0);
  read_deg(m, "heading_deg", a.heading_rad, -360.0, 360.0);
  m.read("speed_mps", a.speed_mps, 0.01, 1.0);
  m.read("distance_m", a.distance_m, -5.0, 5.0);
  std::string dir = "front";
  m.read_choice("direction", dir, {"front", "back"});
  a.fall_front = dir == "front";
  m.read("lie_s", a.lie_s, 0.0, 60.0);
  m.finish();
  return a;
}

RobotConfig parse_robot(const config::Map& m) {
  RobotConfig r;
  m.read("id", r.id, 1, 99);
  m.read("x_m", r.x_m, -20.0, 20.0);
  m.read("y_m", r.y_m, -20.0, 20.0);
  read_deg(m, "heading_deg", r.heading_rad, -360.0, 360.0);
  m.read("loop", r.loop);
  std::string team = r.team == RobotTeam::kOpponent ? "opponent" : "own";
  m.read_choice("team", team, {"own", "opponent"});
  r.team = team == "opponent" ? RobotTeam::kOpponent : RobotTeam::kOwn;
  std::vector<double> area{r.area_x_min_m, r.area_x_max_m, r.area_y_min_m, r.area_y_max_m};
  m.read("area_m", area, 4, -20.0, 20.0);
  if (area[0] >= area[1] || area[2] >= area[3])
    m.fail("area_m", "[x_min, x_max, y_min, y_max] with min < max");
  r.area_x_min_m = area[0];
  r.area_x_max_m = area[1];
  r.area_y_min_m = area[2];
  r.area_y_max_m = area[3];
  for (const config::Map& a : m.list("script")) r.script.push_back(parse_action(a));
  m.finish();
  return r;
}

/// The `camera:` map: intrinsics and the observer pose.
void parse_camera(const config::Map& c, Scenario& s) {
  auto& k = s.intrinsics;
  c.read("width_px", k.width_px, 64, 4096);
  c.read("height_px", k.height_px, 48, 4096);
  c.read("fx_px", k.fx_px, 50.0, 5000.0);
  c.read("fy_px", k.fy_px, 50.0, 5000.0);
  c.read("cx_px", k.cx_px, 0.0, 4096.0);
  c.read("cy_px", k.cy_px, 0.0, 4096.0);
  std::vector<double> d(k.distortion.begin(), k.distortion.end());
  c.read("distortion", d, 8, -10.0, 10.0);
  std::copy(d.begin(), d.end(), k.distortion.begin());
  auto& o = s.observer;
  c.read("x_m", o.x_m, -20.0, 20.0);
  c.read("y_m", o.y_m, -20.0, 20.0);
  read_deg(c, "heading_deg", o.heading_rad, -360.0, 360.0);
  c.read("height_m", o.cam_height_m, 0.2, 3.0);
  read_deg(c, "pitch_deg", o.cam_pitch_rad, -10.0, 60.0);
  read_deg(c, "roll_deg", o.cam_roll_rad, -20.0, 20.0);
  c.finish();
}

/// The `lighting:` map.
void parse_lighting(const config::Map& l, Scenario& s) {
  auto& L = s.lighting;
  l.read("intensity", L.intensity, 0.1, 3.0);
  l.read("intensity_variation", L.intensity_variation, 0.0, 0.9);
  l.read("variation_period_s", L.variation_period_s, 0.5, 3600.0);
  l.read("color_temperature_k", L.color_temperature_k, 2000.0, 12000.0);
  l.read("color_temperature_variation_k", L.color_temperature_variation_k, 0.0, 4000.0);
  l.read("flicker_amplitude", L.flicker_amplitude, 0.0, 0.5);
  l.read("flicker_hz", L.flicker_hz, 0.0, 60.0);
  l.read("sun_patches", L.sun_patches, 0, 8);
  l.read("sun_strength", L.sun_strength, 0.0, 2.0);
  l.read("sun_variation_period_s", L.sun_variation_period_s, 0.5, 3600.0);
  l.read("light_azimuth_deg", L.light_azimuth_deg, -360.0, 360.0);
  l.read("light_elevation_deg", L.light_elevation_deg, 5.0, 90.0);
  l.finish();
}

/// The `effects:` map (camera effects).
void parse_effects(const config::Map& e, Scenario& s) {
  auto& E = s.effects;
  e.read("noise_sigma", E.noise_sigma, 0.0, 40.0);
  e.read("blur_sigma_px", E.blur_sigma_px, 0.0, 5.0);
  e.read("motion_blur_prob", E.motion_blur_prob, 0.0, 1.0);
  e.read("motion_blur_px", E.motion_blur_px, 1.0, 40.0);
  e.read("jpeg_quality", E.jpeg_quality, 0, 100);
  e.read("exposure_gain", E.exposure_gain, 0.2, 4.0);
  e.read("vignetting", E.vignetting, 0.0, 0.9);
  e.finish();
}

/// The `scene:` map: field, carpet, ball, clutter and the referee.
void parse_scene(const config::Map& c, Scenario& s) {
  auto& S = s.scene;
  c.read("field_length_m", S.field_length_m, 2.0, 20.0);
  c.read("field_width_m", S.field_width_m, 2.0, 20.0);
  c.read("border_m", S.border_m, 0.0, 5.0);
  c.read("grass_hue_shift", S.grass_hue_shift, -1.0, 1.0);
  c.read("grass_saturation", S.grass_saturation, 0.0, 2.0);
  c.read("carpet_texture", S.carpet_texture, 0.0, 3.0);
  c.read("carpet_wear", S.carpet_wear, 0.0, 3.0);
  c.read("line_width_m", S.line_width_m, 0.01, 0.2);
  c.read("opponent_marker_rgb", S.opponent_marker_rgb, 3, 0.0, 1.0);
  c.read("goals", S.goals);
  c.read("ball", S.ball);
  c.read("ball_x_m", S.ball_x_m, -20.0, 20.0);
  c.read("ball_y_m", S.ball_y_m, -20.0, 20.0);
  c.read("ball_vx_mps", S.ball_vx_mps, -10.0, 10.0);
  c.read("ball_vy_mps", S.ball_vy_mps, -10.0, 10.0);
  c.read("ball_friction_mps2", S.ball_friction_mps2, 0.0, 10.0);
  c.read("ball_kicks", S.ball_kicks, 0, -3600.0, 3600.0);
  for (std::size_t i = 0; i < S.ball_kicks.size(); i += 3) {
    const bool bad_t = i + 2 >= S.ball_kicks.size() || S.ball_kicks[i] < 0.0 ||
                       (i > 0 && S.ball_kicks[i] < S.ball_kicks[i - 3]);
    const bool bad_v =
        !bad_t && (std::abs(S.ball_kicks[i + 1]) > 10.0 || std::abs(S.ball_kicks[i + 2]) > 10.0);
    if (bad_t || bad_v) {
      c.fail("ball_kicks", "t_s, vx_mps, vy_mps triples, t_s >= 0 ascending, speeds in [-10, 10]");
    }
  }
  c.read("people", S.people, 0, 30);
  c.read("tables", S.tables, 0, 10);
  c.read("walls", S.walls);
  const config::Map r = c.map("referee");
  auto& R = S.referee;
  r.read("enabled", R.enabled);
  r.read("path_m", R.path_m, 0, -20.0, 20.0);
  if (R.path_m.size() % 2 != 0 || (R.enabled && R.path_m.size() < 4)) {
    r.fail("path_m", "an even number of coordinates x0, y0, x1, y1, ... (at least 2 points)");
  }
  r.read("start_s", R.start_s, 0.0, 3600.0);
  r.read("speed_mps", R.speed_mps, 0.1, 3.0);
  r.read("pause_s", R.pause_s, 0.0, 3600.0);
  r.finish();
  c.finish();
}

/// The `network:` map: heading broadcasts, loss, outages.
void parse_network(const config::Map& n, Scenario& s) {
  auto& N = s.network;
  n.read("rate_hz", N.rate_hz, 1.0, 200.0);
  n.read("latency_ms", N.latency_ms, 0.0, 2000.0);
  n.read("jitter_ms", N.jitter_ms, 0.0, 1000.0);
  std::string jd =
      N.jitter_distribution == JitterDistribution::kUniform ? "uniform" : "half_normal";
  n.read_choice("jitter_distribution", jd, {"half_normal", "uniform"});
  N.jitter_distribution =
      jd == "uniform" ? JitterDistribution::kUniform : JitterDistribution::kHalfNormal;
  for (const config::Map& o : n.list("outages")) {
    ScriptedOutage so;
    o.read("start_s", so.start_s, 0.0, 36000.0);
    o.read("duration_s", so.duration_s, 0.0, 36000.0);
    std::vector<double> ids;
    o.read("robot_ids", ids, 0, 0.0, 65535.0);
    for (const double id : ids) {
      if (std::floor(id) != id) o.fail("robot_ids", "a sequence of integer robot ids");
      so.robot_ids.push_back(static_cast<int>(id));
    }
    o.finish();
    N.outages.push_back(std::move(so));
  }
  n.read("loss_prob", N.loss_prob, 0.0, 1.0);
  n.read("burst_enter_prob", N.burst_enter_prob, 0.0, 1.0);
  n.read("burst_exit_prob", N.burst_exit_prob, 0.0, 1.0);
  n.read("burst_loss_prob", N.burst_loss_prob, 0.0, 1.0);
  n.read("outage_rate_per_min", N.outage_rate_per_min, 0.0, 60.0);
  n.read("outage_min_s", N.outage_min_s, 0.0, 600.0);
  n.read("outage_max_s", N.outage_max_s, 0.0, 600.0);
  if (N.outage_max_s < N.outage_min_s) n.fail("outage_max_s", "a value >= outage_min_s");
  n.read("clock_offset_max_ms", N.clock_offset_max_ms, 0.0, 1e7);
  n.read("heading_noise_deg", N.heading_noise_deg, 0.0, 90.0);
  n.read("heading_bias_max_deg", N.heading_bias_max_deg, 0.0, 90.0);
  n.read("disturbance_deg", N.disturbance_deg, 0.0, 90.0);
  n.read("disturbance_scale_m", N.disturbance_scale_m, 0.1, 100.0);
  n.read("sender_rate_limit_hz", N.sender_rate_limit_hz, 0.0, 1000.0);
  n.finish();
}

}  // namespace

int Scenario::frame_count() const { return static_cast<int>(std::lround(duration_s * fps)); }

Scenario parse_scenario(const config::Map& m) {
  Scenario s;
  m.read("name", s.name);
  std::string use = "eval";
  m.read_choice("use", use, {"train", "eval"});
  s.use = use == "train" ? ScenarioUse::kTrain : ScenarioUse::kEval;
  m.read("duration_s", s.duration_s, 0.1, 3600.0);
  m.read("fps", s.fps, 1.0, 120.0);
  int seed = 1;
  m.read("seed", seed, 0, 2000000000);
  s.seed = static_cast<std::uint64_t>(seed);
  parse_camera(m.map("camera"), s);
  parse_lighting(m.map("lighting"), s);
  parse_effects(m.map("effects"), s);
  parse_scene(m.map("scene"), s);
  parse_network(m.map("network"), s);
  if (m.has("camera_motion")) s.camera_motion = parse_camera_motion(m.map("camera_motion"));
  for (const config::Map& r : m.list("robots")) s.robots.push_back(parse_robot(r));
  if (s.robots.empty() || s.robots.size() > 6) m.fail("robots", "a list of 1 to 6 robots");
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (s.robots[i].id == s.robots[j].id) {
        m.fail("robots", "distinct robot ids (id " + std::to_string(s.robots[i].id) + " repeats)");
      }
    }
  }
  m.finish();
  return s;
}

Scenario load_scenario(const std::string& path) {
  Scenario s = parse_scenario(config::Map::load_file(path));
  s.file = path;
  if (s.name.empty()) s.name = std::filesystem::path(path).stem().string();
  return s;
}

std::vector<std::string> scenario_files() {
  std::vector<std::string> out;
  const std::string& dir = data_layout().scenario_dir;
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() == ".yaml") out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace twinsight::sim
