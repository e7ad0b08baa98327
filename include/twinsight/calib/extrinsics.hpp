// Extrinsic calibration from one frame of the field: white line pixels on the green carpet
// are segmented (the centres of short white runs between green, scanned along rows and
// columns) and the camera's height, pitch and roll, with its field pose (x, y, yaw) as
// nuisance parameters, are fitted so that the detected line pixels, cast onto the ground,
// fall on the field-line model: a coarse search around the guess, then Nelder-Mead on a
// robust (Cauchy) cost, then iteratively reweighted Gauss-Newton.
// Conventions as geometry::CameraModel: pitch > 0 looks down, roll > 0 turns the image
// clockwise as seen from behind the camera, yaw > 0 turns left; the field frame as in
// field_lines.hpp. Units: metres, radians, pixels. Pure; thread-compatible.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/calib/field_lines.hpp"
#include "twinsight/geometry/camera.hpp"

namespace twinsight::calib {

/// Where the camera is on the field. Plain data.
struct FieldCameraPose {
  double x_m = 0.0, y_m = 0.0;  ///< Below the optical centre, field frame.
  double yaw_rad = 0.0;         ///< Of the optical axis about field +z, from field +x.
  double height_m = 1.0;        ///< Optical centre above the ground.
  double pitch_rad = 0.3;
  double roll_rad = 0.0;
};

/// The search around the guess. Plain data.
struct ExtrinsicsSearch {
  double xy_range_m = 0.5;     ///< Coarse grid of x and y: guess +- this.
  double yaw_range_rad = 0.2;  ///< guess +- this.
  double height_min_m = 0.3, height_max_m = 2.5;
  double pitch_min_rad = -0.1, pitch_max_rad = 1.0;
};

struct ExtrinsicsResult {
  FieldCameraPose pose;
  double residual_px = 0.0;   ///< RMS distance of the inlier line pixels to the model.
  double inlier_fraction = 0.0;  ///< Line pixels within 3 px of the model.
  int line_pixels = 0;        ///< Line points the fit used.
};

/// Line points (pixels, subpixel) of a BGR frame: centres of white runs of at most
/// `max_run_px` pixels with the carpet's green on both sides, along rows and columns.
std::vector<cv::Point2f> find_line_points(const cv::Mat& bgr, int max_run_px = 90);

/// Fits the pose. Throws CalibError when there are fewer than 50 line points or the fit
/// explains fewer than a third of them.
ExtrinsicsResult fit_extrinsics(const std::vector<cv::Point2f>& line_px,
                                const geometry::CameraCalibration& calibration,
                                const FieldModel& field, const FieldCameraPose& guess,
                                const ExtrinsicsSearch& search = {});

/// The field lines of `field` drawn into a copy of `bgr` as the fitted pose sees them.
cv::Mat draw_field_overlay(const cv::Mat& bgr, const geometry::CameraCalibration& calibration,
                           const FieldModel& field, const FieldCameraPose& pose);

}  // namespace twinsight::calib
