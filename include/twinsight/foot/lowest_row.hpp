// The lowest sole row by excess green, around the row the green mask found.
//
// At a sole's lower edge the HSV green mask is unreliable both ways: the
// contact shadow leaves the grass under a sole dark and unsaturated (taken
// for robot), and the optics blur a sole's last row into the grass, whose
// hue and saturation it keeps (taken for green). Excess green, 2G - R - B,
// separates the two: ~0 for any grey or dark robot part, high for grass even
// in shadow. Here a pixel is sole where its excess green lies at least
// `sole_fraction` of the way from the local grass level (just below it) to
// the sole level (the robot rows above the window); a pixel brighter than
// that grass is a field line, not a (dark) sole. The lowest row of the window
// with a sole pixel, and the mean column of its sole pixels, is the foot.
//
// Pure and single-threaded (thread-compatible). Pixels of the ROI.
#pragma once

#include <opencv2/core.hpp>

namespace twinsight::foot {

/// Parameters (from FootConfig). Plain data.
struct LowestRowParams {
  double sole_fraction = 0.65;  ///< Of the way from grass to sole level a sole pixel reaches.
  int rows_up = 2;              ///< Window: this many rows above the mask's row ...
  int rows_down = 1;            ///< ... to this many below it.
  int grass_below_rows = 3;     ///< Grass level of row y: rows y + this and y + this + 1.
  int grass_halfwidth_px = 3;   ///< ... over columns c +- this.
  double line_margin = 10.0;    ///< Brighter than that grass by this (max of B, G, R): a line.
  double min_contrast = 20.0;   ///< Excess green, grass minus sole, a column needs.
  int span_margin_px = 2;       ///< Columns [lo - this, hi + this] are looked at.
};

enum class LowestRowStatus : unsigned char {
  kFound,        ///< row and u from the sole pixels.
  kNoSole,       ///< No sole pixel in the window (or no sole level): keep the mask's row.
  kOutOfWindow,  ///< The window, its grass rows or the sole rows leave the ROI.
};

/// What was found. Plain data.
struct LowestRow {
  LowestRowStatus status = LowestRowStatus::kNoSole;
  int row = -1;    ///< ROI row.
  double u = 0.0;  ///< Mean ROI column of that row's sole pixels.
  int pixels = 0;  ///< Sole pixels in that row.
};

/// `bgr`: the ROI (8-bit BGR). `robot`: its non-green mask (non-zero =
/// robot), the sole level is read where it is set. `hidden`: pixels of nearer
/// robots' boxes (non-zero), or empty. `row`: the lowest robot row the mask
/// scan found; [lo, hi]: the robot columns of the row it opened on.
LowestRow find_lowest_row(const cv::Mat& bgr, const cv::Mat& robot, const cv::Mat& hidden, int row,
                          int lo, int hi, const LowestRowParams& p);

}  // namespace twinsight::foot
