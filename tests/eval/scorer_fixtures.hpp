// Test helpers for the scorer's inputs: a truth robot, a detection and a
// confirmed tracklet holding it (shared by the scorer and plot tests).
#pragma once
#include <optional>

#include "twinsight/eval/scorer.hpp"

namespace twinsight::eval::fixtures {

/// An upright robot `dist_m` ahead, foot pixel at the box's bottom centre, rho 1 rad.
inline dataset::RobotTruth robot(int id, cv::Rect2f box, double dist_m, double vis = 1.0) {
  dataset::RobotTruth r;
  r.robot_id = id;
  r.box = box;
  r.visible_fraction = vis;
  r.ground_xy_m = {dist_m, 0.0};
  r.foot_px = {box.x + box.width / 2, box.y + box.height};
  r.rel_heading_rad = 1.0;
  return r;
}

/// A detection with a segmented foot and a heading; a valid ground point
/// (ground_x_m, 0) when given.
inline Observation detection(cv::Rect2f box, cv::Point2f foot, double rel_heading,
                             std::optional<double> ground_x_m = std::nullopt) {
  Observation o;
  o.box = box;
  o.foot_status = FootStatus::kSegmented;
  o.foot_px = foot;
  o.has_heading = true;
  o.rel_heading_rad = rel_heading;
  if (ground_x_m) {
    o.ground_status = GroundStatus::kValid;
    o.ground_xy_m = {*ground_x_m, 0.0};
  }
  return o;
}

/// A confirmed tracklet whose newest sample detected `o`.
inline track::Tracklet tracklet(int id, const Observation& o) {
  track::Tracklet t;
  t.id = id;
  t.state = track::TrackletState::kConfirmed;
  track::TrackletSample s;
  s.detected = true;
  s.obs = o;
  t.history.push_front(s);
  return t;
}

}  // namespace twinsight::eval::fixtures
