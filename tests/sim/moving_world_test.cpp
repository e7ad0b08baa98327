// The rolling ball and the moving observer camera, and that scenarios without
// them render exactly as before (the trained models and figures depend on them).
#include <gtest/gtest.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "twinsight/core/angle.hpp"
#include "twinsight/sim/ball.hpp"
#include "twinsight/sim/camera_motion.hpp"
#include "twinsight/sim/scenario.hpp"
#include "twinsight/sim/sequence_writer.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::sim {
namespace {

std::uint64_t fnv(const std::string& s, std::uint64_t h) {
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

// FNV-1a of the frames.csv and gt.csv data rows (each with its '\n') that
// `twinsight sim --scenario FILE --seed SEED --frames N --size 320x180` writes.
std::uint64_t csv_hash(const std::string& scenario_file, std::uint64_t seed, int frames) {
  WorldOptions o;
  o.width_px = 320;
  o.height_px = 180;
  World w(load_scenario(std::string(TWINSIGHT_SOURCE_DIR) + "/config/scenarios/" + scenario_file),
          seed, o);
  std::uint64_t h = 1469598103934665603ULL;
  std::string gt;
  for (int i = 0; i < frames; ++i) {
    const SimFrame f = w.step();
    char buf[512];
    const ObserverPose& p = f.observer;
    std::snprintf(buf, sizeof buf, "%d,%" PRId64 ",%.4f,%.4f,%.6f,%.4f,%.6f,%.6f\n", f.index,
                  static_cast<std::int64_t>(f.stamp_ns), p.x_m, p.y_m, p.heading_rad,
                  p.cam_height_m, p.cam_pitch_rad, p.cam_roll_rad);
    h = fnv(buf, h);
    for (const auto& r : f.robots) gt += gt_row(f.index, r) + "\n";
  }
  return fnv(gt, h);
}

// Golden values printed by scripts of the commit before the ball and camera
// motion existed (python3 FNV-1a over frames.csv rows, then gt.csv rows, of
// `twinsight sim ... --seed 21 --frames 6 --size 320x180`).
TEST(ExistingScenarios, RenderTheSameTruthAsBeforeBallAndCameraMotion) {
  EXPECT_EQ(csv_hash("crossing.yaml", 21, 6), 6983321655393963456ULL);
  EXPECT_EQ(csv_hash("occlusion_long.yaml", 21, 6), 7786563342994476209ULL);
  EXPECT_EQ(csv_hash("dense.yaml", 21, 6), 6858547827144242145ULL);
}

TEST(Ball, StaysPutWithoutVelocityOrKicks) {
  BallMotionConfig c;
  c.x_m = -1.0;
  c.y_m = 0.8;
  BallMotion b(c);
  EXPECT_FALSE(b.animated());
  for (int i = 0; i < 100; ++i) b.step(i / 30.0, 1 / 30.0);
  EXPECT_EQ(b.state().x_m, -1.0);
  EXPECT_EQ(b.state().y_m, 0.8);
}

TEST(Ball, RollsAndStopsAfterVSquaredOverTwoA) {
  BallMotionConfig c;
  c.x_m = 0.0;
  c.y_m = 0.0;
  c.vx_mps = 1.2;
  c.friction_mps2 = 0.4;
  BallMotion b(c);
  EXPECT_TRUE(b.animated());
  for (int i = 0; i < 300; ++i) b.step(i / 30.0, 1 / 30.0);  // 10 s, stopped after 3 s
  EXPECT_NEAR(b.state().x_m, 1.2 * 1.2 / (2 * 0.4), 1e-6);
  EXPECT_DOUBLE_EQ(b.state().y_m, 0.0);
  EXPECT_DOUBLE_EQ(b.state().vx_mps, 0.0);
  // It rolled: rotated about +y (moving along +x) by distance / radius.
  const Eigen::AngleAxisf aa(b.state().orientation);
  EXPECT_GT(std::abs(aa.axis().y()), 0.99F);
}

TEST(Ball, KicksSetTheVelocityAndEdgesBounce) {
  BallMotionConfig c;
  c.x_m = 0.0;
  c.y_m = 0.0;
  c.friction_mps2 = 0.0;
  c.half_length_m = 1.0;
  c.half_width_m = 1.0;
  c.kicks = {1.0, 0.0, 2.0};  // at 1 s: 2 m/s towards +y
  BallMotion b(c);
  for (int i = 0; i < 29; ++i) b.step(i / 30.0, 1 / 30.0);   // up to t = 29/30 s
  EXPECT_EQ(b.state().y_m, 0.0);                             // not kicked yet
  for (int i = 29; i < 60; ++i) b.step(i / 30.0, 1 / 30.0);  // kicked in the step ending at 1 s
  EXPECT_LE(b.state().y_m, 1.0 - c.radius_m + 1e-9);  // 2 m travelled inside a 1 m half width
  EXPECT_LT(b.state().vy_mps, 0.0);                   // bounced back
  EXPECT_NEAR(b.state().vy_mps, -2.0 * c.restitution, 1e-9);
}

TEST(CameraMotion, DisabledIsTheBasePoseAndEnabledMoves) {
  ObserverPose base;
  base.x_m = -4.0;
  base.heading_rad = 0.2;
  CameraMotionConfig m;
  const ObserverPose same = observer_at(base, m, 3.0);
  EXPECT_EQ(same.x_m, base.x_m);
  EXPECT_EQ(same.heading_rad, base.heading_rad);
  m.enabled = true;
  m.pan_amplitude_deg = 20.0;
  m.pan_period_s = 8.0;
  m.walk_speed_mps = 0.5;
  m.walk_heading_deg = 90.0;
  m.walk_distance_m = 1.0;
  const ObserverPose q = observer_at(base, m, 2.0);  // a quarter pan period, 1 m walked
  EXPECT_NEAR(q.heading_rad, 0.2 + deg_to_rad(20.0), 1e-9);
  EXPECT_NEAR(q.y_m, 1.0, 1e-9);
  EXPECT_NEAR(q.x_m, -4.0, 1e-9);
  EXPECT_NEAR(observer_at(base, m, 3.0).y_m, 0.5, 1e-9);  // walking back
  EXPECT_NEAR(observer_at(base, m, 4.0).y_m, 0.0, 1e-9);
}

const char* kMoving = R"(
duration_s: 1
camera: {x_m: -4.0, y_m: 0.0, height_m: 1.0, pitch_deg: 18}
camera_motion: {pan_amplitude_deg: 10, pan_period_s: 2, walk_speed_mps: 0.5, walk_heading_deg: 90,
                bob_amplitude_m: 0.01}
effects: {noise_sigma: 0}
scene: {people: 0, tables: 0, ball_x_m: -2.5, ball_y_m: 0.0, ball_vx_mps: 1.0, ball_kicks: [0.5, 0.0, 1.0]}
robots:
  - {id: 1, x_m: -1.5, y_m: 0.0, heading_deg: 180}
)";

TEST(CameraMotion, ScenarioKeysParseAndUnknownKeysAreRejected) {
  const Scenario s = parse_scenario(config::Map::load_string(kMoving, "m.yaml"));
  EXPECT_TRUE(s.camera_motion.enabled);
  EXPECT_DOUBLE_EQ(s.camera_motion.pan_amplitude_deg, 10.0);
  EXPECT_DOUBLE_EQ(s.scene.ball_vx_mps, 1.0);
  ASSERT_EQ(s.scene.ball_kicks.size(), 3U);
  const Scenario still = parse_scenario(config::Map::load_string("robots: [{id: 1}]", "s.yaml"));
  EXPECT_FALSE(still.camera_motion.enabled);
  EXPECT_THROW(parse_scenario(config::Map::load_string(
                   "camera_motion: {pan_deg: 3}\nrobots: [{id: 1}]", "bad.yaml")),
               config::ConfigError);
  try {
    parse_scenario(
        config::Map::load_string("scene: {ball_kicks: [1.0, 2.0]}\nrobots: [{id: 1}]", "bad.yaml"));
    FAIL() << "expected an error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: scene.ball_kicks"), std::string::npos)
        << e.what();
  }
}

TEST(CameraMotion, EveryFrameHasItsOwnPoseAndTheImageFollows) {
  const Scenario s = parse_scenario(config::Map::load_string(kMoving, "m.yaml"));
  WorldOptions o;
  o.width_px = 320;
  o.height_px = 180;
  World w(s, 3, o);
  Scenario still_s = s;
  still_s.camera_motion.enabled = false;
  World still(still_s, 3, o);
  SimFrame last, last_still;
  for (int i = 0; i < 15; ++i) {
    const SimFrame f = w.step();
    const ObserverPose want = observer_at(s.observer, s.camera_motion, i / s.fps);
    EXPECT_DOUBLE_EQ(f.observer.heading_rad, want.heading_rad) << i;
    EXPECT_DOUBLE_EQ(f.observer.y_m, want.y_m) << i;
    EXPECT_DOUBLE_EQ(f.observer.cam_height_m, want.cam_height_m) << i;
    last = f;
    last_still = still.step();
  }
  EXPECT_GT(last.observer.y_m, 0.2);
  EXPECT_GT(cv::norm(last.bgr, last_still.bgr, cv::NORM_L1), 0.0);
  // The truth follows the camera: the robot's ground point is in the moved observer frame.
  ASSERT_FALSE(last.robots.empty());
  const auto& r = last.robots[0];
  const auto& rs = last_still.robots[0];
  EXPECT_GT(std::abs(r.ground_y_m - rs.ground_y_m), 0.1);
}

TEST(Ball, RollingBallIsDrawnWhereItRolled) {
  // Same world, ball static vs rolling: the images differ only once it moved.
  const char* yaml = R"(
duration_s: 2
camera: {x_m: -4.0, y_m: 0.0, height_m: 1.0, pitch_deg: 18}
effects: {noise_sigma: 0, blur_sigma_px: 0, vignetting: 0}
scene: {people: 0, tables: 0, goals: false, ball_x_m: -2.5, ball_y_m: -0.5, ball_vy_mps: 1.0}
robots:
  - {id: 1, x_m: 2.0, y_m: 2.0, heading_deg: 180}
)";
  const Scenario rolling = parse_scenario(config::Map::load_string(yaml, "b.yaml"));
  Scenario fixed = rolling;
  fixed.scene.ball_vy_mps = 0.0;
  WorldOptions o;
  o.width_px = 320;
  o.height_px = 180;
  o.effects = false;
  World a(rolling, 1, o), b(fixed, 1, o);
  const SimFrame a0 = a.step(), b0 = b.step();
  EXPECT_EQ(cv::norm(a0.bgr, b0.bgr, cv::NORM_L1), 0.0);  // frame 0: same place
  SimFrame a1, b1;
  for (int i = 1; i < 30; ++i) {
    a1 = a.step();
    b1 = b.step();
  }
  cv::Mat diff;
  cv::absdiff(a1.bgr, b1.bgr, diff);
  cv::Mat gray;
  cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
  const cv::Rect changed = cv::boundingRect(gray > 20);
  EXPECT_GT(changed.area(), 0);
  // The ball moved towards +y (the left of the image): the right edge of the change is the old
  // place, its left part the new one, so the change spans more than one ball width.
  EXPECT_GT(changed.width, 2 * changed.height / 3);
}

}  // namespace
}  // namespace twinsight::sim
