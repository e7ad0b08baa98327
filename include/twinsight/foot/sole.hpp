// The lowest sole row, judged against the grass around the robot.
//
// The robot's soles are dark and grey. Grass keeps its chromaticity whether
// lit, in a robot's shadow, worn or in low light (it is darker, not greyer);
// the body and the field lines are grey too but bright. So a pixel is sole
// where its chroma (excess green over brightness sum) is far below the local
// grass's and it is darker than that grass; the lowest rows of such pixels,
// a few rows thick, are the soles' lower edge. The grass level is sampled
// in the robot's own region of interest (the green-mask pixels), never a
// venue constant.
//
// Pure and single-threaded (thread-compatible). Pixels of the ROI.
#pragma once

#include <opencv2/core.hpp>

namespace twinsight::foot {

/// Parameters (from FootConfig). Plain data.
struct SoleParams {
  double chroma_fraction = 0.5;   ///< Sole chroma is below this fraction of the grass's, [0, 1].
  double dark_fraction = 0.6;     ///< Sole brightness (max of B, G, R) below this fraction of the grass's.
  double min_row_fraction = 0.03; ///< Sole pixels a sole row needs, fraction of the search width.
  double thick_fraction = 0.02;   ///< Rows a sole is tall at least, fraction of the box height.
};

/// The grass around a robot: means over the green-mask pixels. Plain data.
struct GrassLevel {
  double chroma = 0.0;      ///< Mean (2G - R - B) / (B + G + R + 1).
  double brightness = 0.0;  ///< Mean max(B, G, R).
  int pixels = 0;           ///< Pixels averaged (0: no grass level).
};

/// Chroma of a BGR pixel: (2G - R - B) / (B + G + R + 1); grass high, grey ~0.
double chroma(const cv::Vec3b& p);

/// The grass level of `bgr` over the pixels where `green` is set and
/// `hidden` (may be empty) is not, every `step`-th row and column.
GrassLevel grass_level(const cv::Mat& bgr, const cv::Mat& green, const cv::Mat& hidden, int step);

/// Whether `p` is a sole pixel against grass `g`.
bool is_sole_pixel(const cv::Vec3b& p, const GrassLevel& g, const SoleParams& params);

enum class SoleStatus : unsigned char {
  kFound,   ///< row and u from the sole pixels.
  kNone,    ///< No sole rows in the window, or no grass level.
};

/// What was found. Plain data.
struct SoleRow {
  SoleStatus status = SoleStatus::kNone;
  int row = -1;    ///< ROI row of the soles' lowest row.
  double u = 0.0;  ///< Mean ROI column of that row's sole pixels.
  int pixels = 0;  ///< Sole pixels in that row.
};

/// Scans `window` (ROI rows and columns) of `bgr` from its bottom row up for
/// the first row whose sole pixels (not `hidden`, which may be empty) number
/// at least min_row_fraction of the window width and go on upwards for
/// thick_fraction x `box_height_px` rows, each with as many.
SoleRow find_sole_row(const cv::Mat& bgr, const cv::Mat& hidden, const cv::Rect& window,
                      const GrassLevel& grass, double box_height_px, const SoleParams& params);

}  // namespace twinsight::foot
