// The live view's picture of one frame: the camera image with the pipeline's
// results drawn on it, plus an inset top-down map and the status line.
//
// Drawn on the image (pixel coordinates of the Scene, times image_scale):
//   - every detection box (thin white) and its foot point (dot: magenta when
//     segmented on the field green, orange when the box bottom was used);
//   - every tracklet box, coloured by the robot it is labelled with (grey when
//     unlabelled, dashed-looking thin when not detected this frame), with
//     "T<id>" and, when labelled, "R<robot> <confidence> <state>";
//   - a heading dial above each labelled or detected tracklet: the seen heading
//     (yellow) and the robot's broadcast heading (cyan, only while the stream is
//     fresh, ident::IdState::kIdentified), both drawn top-down in the observer
//     frame (up = the observer's forward x axis, left = its y axis);
//   - a header strip: frame number, stamp, counts, and the last status line
//     (wrapped to the image width).
// The inset map (bottom right) shows the observer at the bottom centre, the
// ground points of the detections (small white dots) and the robots' filtered
// positions (coloured discs, hollow when predicted) with heading arrows, on a
// grid of 1 m (2 m beyond 10 m of range) with a scale label.
//
// Pure and deterministic; thread-compatible (the view thread calls it).
#pragma once
#include <opencv2/core.hpp>
#include <string>

#include "twinsight/view/scene.hpp"

namespace twinsight::view {

struct AnnotateOptions {
  /// psi_obs: the observer's absolute heading, rad. Absolute (field-frame)
  /// headings are drawn as heading - psi_obs in the observer frame.
  double observer_heading_rad = 0.0;
  /// Output pixels per Scene pixel (the view may downscale the frame), (0, 4].
  double image_scale = 1.0;
  /// Forward extent of the inset map, m (lateral extent: the same, centred).
  double map_range_m = 8.0;
  /// Side of the square inset map, pixels of the output; 0 = no map.
  int map_size_px = 240;
  /// Length of heading arrows on the image, output pixels.
  int dial_radius_px = 16;
  /// The last status line of the daemon (may be empty).
  std::string status_line;
};

/// Colour (BGR) of robot `id` (stable per id; grey for id < 0).
cv::Scalar robot_colour(int id);

/// Annotates a copy of `bgr` (8-bit, 1 or 3 channels; other inputs are
/// converted). An empty `bgr` gives a 640x360 black canvas with the header and
/// the map. Never throws on odd scenes (boxes outside the image, NaN
/// coordinates are skipped). The result is 8-bit BGR.
cv::Mat annotate(const cv::Mat& bgr, const Scene& scene, const AnnotateOptions& options);

/// Where the inset map is drawn in an output of `image_size` (empty rect: none).
cv::Rect map_rect(cv::Size image_size, const AnnotateOptions& options);
/// The output pixel of observer-frame ground point `xy_m` inside `map`.
cv::Point2d map_pixel(const cv::Rect& map, double map_range_m, cv::Point2d xy_m);

}  // namespace twinsight::view
