// The identifier on real track::Tracker output (contract check: history order,
// stamps, lifecycle), two robots crossing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ident/scenario.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/track/tracker.hpp"

namespace twinsight::ident {
namespace {

using testing::ScriptedLookup;
using testing::stamp_of;
using testing::to_pixel;

Observation observe(const cv::Point2d& ground_m, double heading_rad, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.2);
  Observation o;
  const cv::Point2f c = to_pixel(ground_m);
  o.box = cv::Rect2f(c.x - 30.F, c.y - 80.F, 60.F, 160.F);
  o.score = 1.0F;
  o.has_heading = true;
  o.abs_heading_rad = wrap_angle(heading_rad + noise(rng));
  o.heading_confidence = 0.7;
  o.foot_status = FootStatus::kSegmented;
  o.foot_px = {c.x, c.y + 80.F};
  o.ground_status = GroundStatus::kValid;
  o.ground_xy_m = ground_m;
  o.bearing_rad = std::atan2(ground_m.y, ground_m.x);
  return o;
}

TEST(IdentifierWithTracker, CrossingRobotsAreLabelledByTheirHeadings) {
  ScriptedLookup lookup;
  lookup.listed = {1, 2};
  lookup.streams[1] = [](int) { return 0.2; };
  lookup.streams[2] = [](int) { return 1.9; };
  track::Tracker tracker(track::TrackerConfig{}, cv::Size(1280, 720));
  Identifier ident;
  std::mt19937 rng(17);
  int checked = 0;
  for (int f = 0; f < 90; ++f) {
    const cv::Point2d p1(3.0, 1.5 - 3.0 * f / 60.0);
    const cv::Point2d p2(3.0, -1.5 + 3.0 * f / 60.0);
    const std::vector<Observation> dets = {observe(p1, 0.2, rng), observe(p2, 1.9, rng)};
    const auto& tracklets = tracker.update(dets, stamp_of(f));
    const auto& est = ident.update(tracklets, lookup, stamp_of(f));
    ASSERT_TRUE(testing::labels_unique(est));
    if (f < 10 || (f >= 27 && f < 45)) continue;  // start-up and the crossing itself
    for (const auto& [robot, truth] : {std::pair{1, p1}, std::pair{2, p2}}) {
      const RobotEstimate& e = *testing::find_robot(est, robot);
      ASSERT_GE(e.tracklet_id, 0) << "frame " << f << " robot " << robot;
      const auto it = std::find_if(tracklets.begin(), tracklets.end(),
                                   [&](const auto& t) { return t.id == e.tracklet_id; });
      ASSERT_NE(it, tracklets.end());
      EXPECT_LT(cv::norm(it->pos_px - to_pixel(truth)), 40.0)
          << "frame " << f << " robot " << robot;
      EXPECT_EQ(e.state, IdState::kIdentified);
      EXPECT_LT(cv::norm(e.ground_xy_m - truth), 0.3) << "frame " << f << " robot " << robot;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2 * (90 - 10 - 18));
}

}  // namespace
}  // namespace twinsight::ident
