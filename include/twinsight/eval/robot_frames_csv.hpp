// Table1::robot_frames as CSV, one row per truth robot per frame, for failure
// analysis outside the tool (`twinsight eval --out DIR` writes
// DIR/<seq>/robot_frames.csv). Columns, in order:
//   frame, robot_id, state (not_visible|missed|not_counted|unlabelled|right|wrong),
//   label, distance_m, visible_fraction, fallen (0/1),
//   true_foot_u_px, true_foot_v_px, box_x_px, box_y_px, box_w_px, box_h_px,
//   foot_u_px, foot_v_px, foot_status (not_computed|segmented|box_bottom),
//   foot_error_px, true_rel_heading_deg, rel_heading_deg, heading_error_deg,
//   ground_error_m, counted (0/1: an eligible robot, in Table 1's counts; a
//   matched robot under 50 % visible or out of range has a box but is not)
// Unmeasured values are empty fields. Pure; thread-compatible.
#pragma once
#include <ostream>
#include <string>

#include "twinsight/core/status.hpp"
#include "twinsight/eval/scorer.hpp"

namespace twinsight::eval {

/// Writes the header line and every row of t.robot_frames to `os`.
void write_robot_frames_csv(const Table1& t, std::ostream& os);
/// Same, into the file `path`; kIoError naming the file when it cannot be written.
Status write_robot_frames_csv(const Table1& t, const std::string& path);

[[nodiscard]] const char* to_string(RobotFrameState s);
/// The foot_status column's words: not_computed | segmented | box_bottom.
[[nodiscard]] const char* to_string(FootStatus s);

}  // namespace twinsight::eval
