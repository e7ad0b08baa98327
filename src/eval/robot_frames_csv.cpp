#include "twinsight/eval/robot_frames_csv.hpp"

#include <cmath>
#include <fstream>

#include "twinsight/core/angle.hpp"

namespace twinsight::eval {
namespace {

// A finite value, or nothing (an empty CSV field).
void field(std::ostream& os, double v) {
  os << ',';
  if (std::isfinite(v)) os << v;
}

}  // namespace

const char* to_string(FootStatus s) {
  switch (s) {
    case FootStatus::kSegmented:
      return "segmented";
    case FootStatus::kBoxBottom:
      return "box_bottom";
    case FootStatus::kNotComputed:
      break;
  }
  return "not_computed";
}

const char* to_string(RobotFrameState s) {
  switch (s) {
    case RobotFrameState::kNotVisible:
      return "not_visible";
    case RobotFrameState::kMissed:
      return "missed";
    case RobotFrameState::kNotCounted:
      return "not_counted";
    case RobotFrameState::kUnlabelled:
      return "unlabelled";
    case RobotFrameState::kRight:
      return "right";
    case RobotFrameState::kWrong:
      return "wrong";
  }
  return "unknown";
}

void write_robot_frames_csv(const Table1& t, std::ostream& os) {
  os << "frame,robot_id,state,label,distance_m,visible_fraction,fallen,true_foot_u_px,"
        "true_foot_v_px,box_x_px,box_y_px,box_w_px,box_h_px,foot_u_px,foot_v_px,foot_status,"
        "foot_error_px,true_rel_heading_deg,rel_heading_deg,heading_error_deg,ground_error_m,"
        "counted\n";
  const double nan = std::nan("");
  for (const RobotFrame& r : t.robot_frames) {
    const bool matched = r.box.width > 0.0F;
    os << r.frame << ',' << r.robot_id << ',' << to_string(r.state) << ',' << r.label;
    field(os, r.distance_m);
    field(os, r.visible_fraction);
    os << ',' << (r.fallen ? 1 : 0);
    field(os, r.true_foot_px.x);
    field(os, r.true_foot_px.y);
    field(os, matched ? r.box.x : nan);
    field(os, matched ? r.box.y : nan);
    field(os, matched ? r.box.width : nan);
    field(os, matched ? r.box.height : nan);
    field(os, r.foot_px.x);
    field(os, r.foot_px.y);
    os << ',' << to_string(r.foot_status);
    field(os, r.foot_error_px);
    field(os, rad_to_deg(r.true_rel_heading_rad));
    field(os, rad_to_deg(r.rel_heading_rad));
    field(os, rad_to_deg(r.heading_error_rad));
    field(os, r.ground_error_m);
    os << ',' << (r.counted ? 1 : 0) << '\n';
  }
}

Status write_robot_frames_csv(const Table1& t, const std::string& path) {
  std::ofstream os(path);
  if (!os) return Status::error(StatusCode::kIoError, path + ": cannot be opened for writing");
  write_robot_frames_csv(t, os);
  os.flush();
  if (!os) return Status::error(StatusCode::kIoError, path + ": write failed");
  return Status::ok();
}

}  // namespace twinsight::eval
