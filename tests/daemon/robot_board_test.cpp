// What the camera last made of each robot (RobotBoard) and its ages (seen_at).
#include "twinsight/daemon/robot_board.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace twinsight::daemon {
namespace {

constexpr TimeNs kMs = 1'000'000;

ident::RobotEstimate estimate(int id, ident::IdState st, TimeNs seen, double x, double y) {
  ident::RobotEstimate e;
  e.robot_id = id;
  e.state = st;
  e.last_seen_ns = seen;
  e.ground_xy_m = {x, y};
  return e;
}

TEST(RobotBoard, KeepsThePositionOfTheLastFrameThatSawEachRobot) {
  RobotBoard b;
  b.publish({estimate(2, ident::IdState::kIdentified, 100 * kMs, 1.0, 0.5),
             estimate(1, ident::IdState::kLost, 0, 0.0, 0.0)});
  // Next frame: robot 2 only predicted (same last_seen, a predicted position), robot 3 new.
  b.publish({estimate(2, ident::IdState::kPredicted, 100 * kMs, 1.4, 0.7),
             estimate(3, ident::IdState::kPositionOnly, 133 * kMs, -0.5, 2.0),
             estimate(-1, ident::IdState::kIdentified, 133 * kMs, 9.0, 9.0)});  // no id: ignored
  const std::vector<RobotSighting> s = b.snapshot();
  ASSERT_EQ(s.size(), 3U);
  EXPECT_EQ(s[0].robot_id, 1);
  EXPECT_EQ(s[0].last_seen_ns, 0);
  EXPECT_EQ(s[1].robot_id, 2);
  EXPECT_EQ(s[1].state, ident::IdState::kPredicted);
  EXPECT_EQ(s[1].last_seen_ns, 100 * kMs);
  EXPECT_DOUBLE_EQ(s[1].x_m, 1.0);  // where it was seen, not where it is predicted
  EXPECT_DOUBLE_EQ(s[1].y_m, 0.5);
  EXPECT_EQ(s[2].robot_id, 3);
  EXPECT_DOUBLE_EQ(s[2].x_m, -0.5);
}

TEST(RobotBoard, SeenAtGivesTheAgeOrNever) {
  const RobotSeen never = seen_at(RobotSighting{4}, 500 * kMs);
  EXPECT_FALSE(never.seen_age_ms.has_value());
  RobotSighting s{5, ident::IdState::kIdentified, 380 * kMs, 2.0, -1.0};
  const RobotSeen r = seen_at(s, 500 * kMs);
  ASSERT_TRUE(r.seen_age_ms.has_value());
  EXPECT_DOUBLE_EQ(*r.seen_age_ms, 120.0);
  EXPECT_DOUBLE_EQ(*seen_at(s, 300 * kMs).seen_age_ms, 0.0);  // a later frame stamp: age 0
}

// Written by one thread (the pipeline's), read by another (the status timer's).
TEST(RobotBoard, PublishAndSnapshotFromTwoThreads) {
  RobotBoard b;
  std::thread writer([&b] {
    for (int i = 1; i <= 2000; ++i) {
      b.publish({estimate(1, ident::IdState::kIdentified, i * kMs, i * 0.001, 0.0)});
    }
  });
  TimeNs last = 0;
  for (int i = 0; i < 2000; ++i) {
    for (const RobotSighting& s : b.snapshot()) {
      EXPECT_GE(s.last_seen_ns, last);  // never goes back
      EXPECT_NEAR(s.x_m, static_cast<double>(s.last_seen_ns / kMs) * 0.001, 1e-12);
      last = s.last_seen_ns;
    }
  }
  writer.join();
  EXPECT_EQ(b.snapshot().at(0).last_seen_ns, 2000 * kMs);
}

}  // namespace
}  // namespace twinsight::daemon
