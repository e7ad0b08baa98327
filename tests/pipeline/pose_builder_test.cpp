#include "twinsight/pipeline/pose_builder.hpp"

#include <gtest/gtest.h>

namespace twinsight::pipeline {
namespace {

TEST(PoseBuilder, SendsOnlyKnownRobotsWithStateBits) {
  FrameOutput out;
  out.stamp_ns = from_seconds(10.0);
  ident::RobotEstimate a;
  a.robot_id = 1;
  a.state = ident::IdState::kIdentified;
  a.ground_xy_m = {2.0, 1.0};
  a.last_seen_ns = out.stamp_ns;
  a.confidence = 0.8;
  ident::RobotEstimate b = a;
  b.robot_id = 2;
  b.state = ident::IdState::kPredicted;
  b.last_seen_ns = from_seconds(9.5);
  ident::RobotEstimate lost = a;
  lost.robot_id = 3;
  lost.state = ident::IdState::kLost;
  out.robots = {a, b, lost};
  ObserverPose obs;
  obs.field_pose_known = true;
  obs.field_x_m = 1.0;
  obs.heading_rad = 3.14159265358979 / 2;  // facing field +y
  const pose::PosePacket p = build_pose_packet(out, obs);
  ASSERT_EQ(p.robots.size(), 2U);
  EXPECT_EQ(p.robots[0].robot_id, 1);
  EXPECT_TRUE(p.robots[0].state & pose::kVisible);
  EXPECT_TRUE(p.robots[0].state & pose::kHeadingIdentified);
  EXPECT_TRUE(p.robots[1].state & pose::kPredicted);
  EXPECT_FALSE(p.robots[1].state & pose::kVisible);
  EXPECT_EQ(p.robots[1].age_ms, 500U);
  // Observer at (1, 0) facing +y: a robot 2 m ahead, 1 m left is at field (0, 2).
  EXPECT_NEAR(p.robots[0].field_x_m, 0.0, 1e-5);
  EXPECT_NEAR(p.robots[0].field_y_m, 2.0, 1e-5);
  EXPECT_TRUE(p.flags & pose::kObserverPoseKnown);
}

}  // namespace
}  // namespace twinsight::pipeline
