// Which camera pose, heading and frame one frame uses for each combination of fresh, stale
// and missing observer inputs, and how that reaches the pose packet.
#include "twinsight/pipeline/observer_frame.hpp"

#include <gtest/gtest.h>

#include "twinsight/core/angle.hpp"

namespace twinsight::pipeline {
namespace {

using net::InputStatus;
using net::ObserverInput;
using pose::InputState;
using pose::ObserverInputBit;

net::ObserverSample sample(InputStatus heading, InputStatus joints, InputStatus trunk,
                           InputStatus field) {
  net::ObserverSample s;
  s.status = {heading, joints, trunk, field};
  s.values.heading_rad = 1.0;
  s.values.pan_rad = 0.3;
  s.values.tilt_rad = 0.4;
  s.values.trunk_pitch_rad = 0.1;
  s.values.field_x_m = 2.0;
  s.values.field_y_m = -1.0;
  s.values.field_theta_rad = kPi / 2;
  s.values.has_field_cov = true;
  s.values.field_cov = {0.04, 0.01, 0.0, 0.09, 0.0, 0.0025};
  return s;
}

geometry::CameraConfig static_camera() {
  geometry::CameraConfig c;
  c.height_m = 1.0;
  c.pitch_rad = 0.2;
  c.observer_heading_rad = -0.5;
  return c;
}

TEST(ObserverFrame, AllFreshUsesTheChainTheHeadingAndTheFieldFrame) {
  const geometry::KinematicChainConfig chain;
  const ObserverFrame f = resolve_observer_frame(
      sample(InputStatus::kFresh, InputStatus::kFresh, InputStatus::kFresh, InputStatus::kFresh),
      static_camera(), chain);
  geometry::ChainInput in = geometry::nominal_input(chain, 0.3, 0.4);
  in.trunk_pitch_rad = 0.1;
  const geometry::ChainPose cp = geometry::camera_pose_from_chain(chain, in);
  EXPECT_EQ(f.camera.pitch_rad, cp.camera.pitch_rad);
  EXPECT_EQ(f.camera.yaw_rad, cp.camera.yaw_rad);
  EXPECT_EQ(f.observer.camera_offset_x_m, cp.offset_x_m);
  EXPECT_EQ(f.heading_rad, 1.0);
  EXPECT_TRUE(f.observer.field_pose_known);
  EXPECT_EQ(f.observer.heading_rad, kPi / 2);  // the field transform uses the field yaw
  EXPECT_EQ(f.observer.inputs & pose::kInputsStaticCamera, 0);
  for (auto b : {ObserverInputBit::kHeading, ObserverInputBit::kHeadJoints,
                 ObserverInputBit::kTrunk, ObserverInputBit::kFieldPose}) {
    EXPECT_EQ(pose::input_state(f.observer.inputs, b), InputState::kFresh);
  }
}

TEST(ObserverFrame, StaleJointsFallBackToTheStaticCameraAndSaySo) {
  const ObserverFrame f = resolve_observer_frame(
      sample(InputStatus::kMissing, InputStatus::kStale, InputStatus::kMissing,
             InputStatus::kStale),
      static_camera(), {});
  EXPECT_EQ(f.camera.height_m, 1.0);
  EXPECT_EQ(f.camera.pitch_rad, 0.2);
  EXPECT_EQ(f.heading_rad, -0.5);
  EXPECT_FALSE(f.observer.heading_known);
  EXPECT_FALSE(f.observer.field_pose_known);
  EXPECT_NE(f.observer.inputs & pose::kInputsStaticCamera, 0);
  EXPECT_EQ(pose::input_state(f.observer.inputs, ObserverInputBit::kHeading), InputState::kMissing);
  EXPECT_EQ(pose::input_state(f.observer.inputs, ObserverInputBit::kHeadJoints), InputState::kStale);
  EXPECT_EQ(pose::input_state(f.observer.inputs, ObserverInputBit::kFieldPose), InputState::kStale);
}

TEST(ObserverFrame, MissingTrunkUsesTheNominalPostureFlagged) {
  const geometry::KinematicChainConfig chain;
  const ObserverFrame f = resolve_observer_frame(
      sample(InputStatus::kFresh, InputStatus::kFresh, InputStatus::kMissing,
             InputStatus::kMissing),
      static_camera(), chain);
  const geometry::ChainPose cp =
      geometry::camera_pose_from_chain(chain, geometry::nominal_input(chain, 0.3, 0.4));
  EXPECT_EQ(f.camera.pitch_rad, cp.camera.pitch_rad);
  EXPECT_EQ(pose::input_state(f.observer.inputs, ObserverInputBit::kTrunk), InputState::kMissing);
}

TEST(ObserverFrame, FieldPoseGivesTheHeadingWhenTheOwnStreamIsStale) {
  const ObserverFrame f = resolve_observer_frame(
      sample(InputStatus::kStale, InputStatus::kFresh, InputStatus::kFresh, InputStatus::kFresh),
      static_camera(), {});
  EXPECT_EQ(f.heading_rad, kPi / 2);
  EXPECT_TRUE(f.observer.heading_known);
  EXPECT_EQ(pose::input_state(f.observer.inputs, ObserverInputBit::kHeading), InputState::kStale);
}

TEST(ObserverFrame, StaticModeUsesNoInput) {
  const ObserverFrame f = static_observer_frame(static_camera());
  EXPECT_EQ(f.camera.height_m, 1.0);
  EXPECT_EQ(f.heading_rad, -0.5);
  EXPECT_EQ(f.observer.inputs, pose::kInputsStaticCamera);
  EXPECT_EQ(pose::input_state(f.observer.inputs, ObserverInputBit::kHeading), InputState::kNotUsed);
}

TEST(ObserverFrame, PacketCarriesFrameInputsCovarianceAndOffsets) {
  const ObserverFrame f = resolve_observer_frame(
      sample(InputStatus::kFresh, InputStatus::kFresh, InputStatus::kFresh, InputStatus::kFresh),
      static_camera(), {});
  FrameOutput out;
  ident::RobotEstimate r;
  r.robot_id = 2;
  r.state = ident::IdState::kIdentified;
  r.ground_xy_m = {1.0, 0.0};
  out.robots = {r};
  const pose::PosePacket p = build_pose_packet(out, f.observer);
  EXPECT_EQ(p.frame, pose::PoseFrame::kField);
  EXPECT_EQ(p.inputs, f.observer.inputs);
  EXPECT_FLOAT_EQ(p.observer_cov_xx_m2, 0.04F);
  EXPECT_FLOAT_EQ(p.observer_cov_xy_m2, 0.01F);
  EXPECT_FLOAT_EQ(p.observer_cov_yy_m2, 0.09F);
  EXPECT_FLOAT_EQ(p.observer_cov_theta_rad2, 0.0025F);
  ASSERT_EQ(p.robots.size(), 1U);
  const double ex = 1.0 + f.observer.camera_offset_x_m;
  const double ey = f.observer.camera_offset_y_m;
  EXPECT_NEAR(p.robots[0].x_m, ex, 1e-6);
  EXPECT_NEAR(p.robots[0].y_m, ey, 1e-6);
  // Observer at (2, -1) facing field +y: (ex, ey) ahead/left lands at (2 - ey, -1 + ex).
  EXPECT_NEAR(p.robots[0].field_x_m, 2.0 - ey, 1e-5);
  EXPECT_NEAR(p.robots[0].field_y_m, -1.0 + ex, 1e-5);
  EXPECT_TRUE(p.robots[0].state & pose::kFieldPositionValid);
  // Without a fresh field pose: egocentric only.
  const ObserverFrame g = resolve_observer_frame(
      sample(InputStatus::kFresh, InputStatus::kFresh, InputStatus::kFresh, InputStatus::kStale),
      static_camera(), {});
  const pose::PosePacket q = build_pose_packet(out, g.observer);
  EXPECT_EQ(q.frame, pose::PoseFrame::kEgocentric);
  EXPECT_FALSE(q.robots[0].state & pose::kFieldPositionValid);
}

}  // namespace
}  // namespace twinsight::pipeline
