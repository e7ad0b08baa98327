#include "twinsight/view/scene.hpp"

#include <gtest/gtest.h>

namespace twinsight::view {
namespace {

TEST(Scene, CopiesTheResultWithoutTrackletHistory) {
  pipeline::FrameOutput out;
  out.stamp_ns = 123;
  Observation o;
  o.box = {1, 2, 3, 4};
  out.observations = {o, o};
  track::Tracklet detected;
  detected.id = 4;
  detected.state = track::TrackletState::kConfirmed;
  detected.box = {10, 20, 30, 40};
  track::TrackletSample now;
  now.detected = true;
  now.obs.box = {11, 21, 31, 41};
  detected.history.assign(30, now);
  track::Tracklet predicted;
  predicted.id = 5;
  predicted.history.push_back({});
  out.tracklets = {detected, predicted};
  ident::RobotEstimate r;
  r.robot_id = 1;
  r.tracklet_id = 4;
  out.robots = {r};

  Scene s;
  s.tracklets.resize(9);  // overwritten, not appended to
  fill_scene(out, 77, s);
  EXPECT_EQ(s.seq, 77U);
  EXPECT_EQ(s.stamp_ns, 123);
  EXPECT_EQ(s.observations.size(), 2U);
  ASSERT_EQ(s.tracklets.size(), 2U);
  EXPECT_EQ(s.tracklets[0].id, 4);
  EXPECT_TRUE(s.tracklets[0].detected);
  EXPECT_FLOAT_EQ(s.tracklets[0].obs.box.x, 11);
  EXPECT_FLOAT_EQ(s.tracklets[0].box.x, 10);
  EXPECT_FALSE(s.tracklets[1].detected);
  ASSERT_EQ(s.robots.size(), 1U);
  EXPECT_EQ(s.robots[0].tracklet_id, 4);
}

}  // namespace
}  // namespace twinsight::view
