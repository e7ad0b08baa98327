// The field-line model the extrinsic calibration fits to: touch and goal lines, the halfway
// line, the centre circle and both goal areas, as the sim draws them (field frame: origin at
// the field centre, x along the length, y along the width, metres). Plain data and pure
// functions; thread-safe.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

namespace twinsight::calib {

struct FieldModel {
  double length_m = 9.0;                 ///< Between the goal lines.
  double width_m = 6.0;                  ///< Between the touch lines.
  double goal_area_depth_m = 1.0;        ///< From the goal line into the field.
  double goal_area_width_m = 5.0;        ///< Along the goal line.
  double centre_circle_radius_m = 0.75;  ///< Of the circle's centre line.
};

/// A straight line piece of the model, field frame.
struct FieldSegment {
  cv::Point2d a, b;
};

/// The model's straight lines (the centre circle apart).
std::vector<FieldSegment> field_segments(const FieldModel& field);

/// Distance (m) from a ground point to the nearest line of the model (centre lines).
double distance_to_lines_m(const FieldModel& field, const std::vector<FieldSegment>& segments,
                           cv::Point2d p_m);

}  // namespace twinsight::calib
