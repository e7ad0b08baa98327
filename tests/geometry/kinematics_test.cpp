// Forward kinematics of the camera chain, against poses worked out by hand from the igus
// URDF's origins (docs/observer_state.md, "Kinematic chain").
#include "twinsight/geometry/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "twinsight/core/angle.hpp"

namespace twinsight::geometry {
namespace {

constexpr double kEps = 1e-9;
// camera_joint roll = -(pi/2 + delta): the igus camera looks delta below the head's x axis.
const double kDelta = 1.60399263964928 - kPi / 2;  // 0.0331963 rad
constexpr double kNeckX = -0.0284999999999998, kNeckZ = 0.1365, kHeadZ = 0.0504999999999999;
constexpr double kCamX = 0.0735836299363487, kCamY = -0.0320999963345818,
                 kCamZ = 0.070595781755363;

void expect_pose(const ChainPose& p, double height, double pitch, double roll, double yaw,
                 double ox, double oy) {
  EXPECT_NEAR(p.camera.height_m, height, kEps);
  EXPECT_NEAR(p.camera.pitch_rad, pitch, kEps);
  EXPECT_NEAR(p.camera.roll_rad, roll, kEps);
  EXPECT_NEAR(p.camera.yaw_rad, yaw, kEps);
  EXPECT_NEAR(p.offset_x_m, ox, kEps);
  EXPECT_NEAR(p.offset_y_m, oy, kEps);
}

TEST(Kinematics, IgusStandingStraightLooksAheadSlightlyDown) {
  const KinematicChainConfig c;
  const ChainPose p = camera_pose_from_chain(c, nominal_input(c, 0.0, 0.0));
  // 0.562 + 0.1365 + 0.0505 + 0.0706 = 0.8196 m; 4.5 cm ahead of and 3.2 cm right of the trunk.
  expect_pose(p, 0.562 + kNeckZ + kHeadZ + kCamZ, kDelta, 0.0, 0.0, kNeckX + kCamX, kCamY);
  EXPECT_NEAR(p.camera.height_m, 0.8195958, 1e-6);
  EXPECT_NEAR(p.camera.pitch_rad, 0.0331963, 1e-6);
}

TEST(Kinematics, PanTurnsTheCameraAboutTheNeckAxis) {
  const KinematicChainConfig c;
  const ChainPose p = camera_pose_from_chain(c, nominal_input(c, kPi / 2, 0.0));
  // The neck origin's -0.1456 rad yaw and the head origin's +0.1456 cancel about z, so the
  // camera's (x, y) in the head frame turns by exactly the pan: (x, y) -> (-y, x).
  expect_pose(p, 0.562 + kNeckZ + kHeadZ + kCamZ, kDelta, 0.0, kPi / 2, kNeckX - kCamY, kCamX);
}

TEST(Kinematics, TiltPitchesTheCameraAboutTheHeadAxis) {
  const KinematicChainConfig c;
  const double t = 0.5;
  const ChainPose p = camera_pose_from_chain(c, nominal_input(c, 0.0, t));
  const double x = kCamX * std::cos(t) + kCamZ * std::sin(t);
  const double z = -kCamX * std::sin(t) + kCamZ * std::cos(t);
  expect_pose(p, 0.562 + kNeckZ + kHeadZ + z, t + kDelta, 0.0, 0.0, kNeckX + x, kCamY);
}

TEST(Kinematics, TrunkPitchLeansTheWholeChainAboutTheTrunkOrigin) {
  const KinematicChainConfig c;
  ChainInput in = nominal_input(c, 0.0, 0.0);
  in.trunk_pitch_rad = 0.2;
  in.trunk_height_m = 0.5;
  const ChainPose p = camera_pose_from_chain(c, in);
  const double cx = kNeckX + kCamX, cz = kNeckZ + kHeadZ + kCamZ;
  expect_pose(p, 0.5 - cx * std::sin(0.2) + cz * std::cos(0.2), 0.2 + kDelta, 0.0, 0.0,
              cx * std::cos(0.2) + cz * std::sin(0.2), kCamY);
}

/// A chain with no offsets and the standard optical rotation: the pose is the joint angles.
KinematicChainConfig bare_chain() {
  KinematicChainConfig c;
  c.neck = {};
  c.head = {};
  c.camera = {{0.0, 0.0, 0.0}, {-kPi / 2, 0.0, -kPi / 2}};
  c.trunk_height_m = 1.0;
  return c;
}

TEST(Kinematics, BareChainGivesTheJointAnglesBack) {
  const KinematicChainConfig c = bare_chain();
  expect_pose(camera_pose_from_chain(c, nominal_input(c, 0.3, 0.4)), 1.0, 0.4, 0.0, 0.3, 0.0, 0.0);
  ChainInput in = nominal_input(c, 0.0, 0.0);
  in.trunk_roll_rad = 0.1;
  expect_pose(camera_pose_from_chain(c, in), 1.0, 0.0, 0.1, 0.0, 0.0, 0.0);
  in = nominal_input(c, -1.0, 0.0);
  expect_pose(camera_pose_from_chain(c, in), 1.0, 0.0, 0.0, -1.0, 0.0, 0.0);
}

TEST(Kinematics, ChainPoseAgreesWithTheCameraModelsGroundProjection) {
  // The optical axis of the bare chain at tilt t hits the ground at height / tan(t) ahead.
  const KinematicChainConfig c = bare_chain();
  const ChainPose p = camera_pose_from_chain(c, nominal_input(c, 0.0, 0.5));
  CameraCalibration cal;
  cal.camera_matrix = cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1);
  cal.image_width_px = 640;
  cal.image_height_px = 480;
  const CameraModel m(cal, p.camera);
  const auto g = m.pixel_to_ground({320.0F, 240.0F});
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->x, 1.0 / std::tan(0.5), 1e-4);
  EXPECT_NEAR(g->y, 0.0, 1e-4);
}

TEST(Kinematics, ConfigKeysAreCheckedAndNamed) {
  const auto parse = [](const std::string& y) {
    return parse_kinematic_chain_config(config::Map::load_string(y, "k.yaml").map("kinematics"));
  };
  const KinematicChainConfig c = parse("kinematics: {trunk_height_m: 0.5, neck_xyz_m: [0, 0, 0.2]}\n");
  EXPECT_EQ(c.trunk_height_m, 0.5);
  EXPECT_EQ(c.neck.xyz_m[2], 0.2);
  EXPECT_EQ(c.camera.rpy_rad[2], KinematicChainConfig{}.camera.rpy_rad[2]);
  for (const auto& [yaml, key] : {std::pair{"kinematics: {trunk_height_m: 0}\n", "kinematics.trunk_height_m"},
                                  std::pair{"kinematics: {neck_xyz_m: [0, 0]}\n", "kinematics.neck_xyz_m"},
                                  std::pair{"kinematics: {camera_rpy_rad: [0, 0, 9]}\n", "kinematics.camera_rpy_rad"},
                                  std::pair{"kinematics: {trunk_pitch_rad: 2}\n", "kinematics.trunk_pitch_rad"},
                                  std::pair{"kinematics: {head_len_m: 1}\n", "kinematics.head_len_m"}}) {
    try {
      (void)parse(yaml);
      ADD_FAILURE() << yaml;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace twinsight::geometry
