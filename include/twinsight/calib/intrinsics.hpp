// Intrinsic calibration: views of a board (from image files or a live stream) -> OpenCV's
// rational model (fx, fy, cx, cy; k1, k2, p1, p2, k3, k4, k5, k6) by cv::calibrateCamera,
// with the reprojection error per view and overall, and a coverage check of where in the
// image the board's corners were seen. Units: pixels.
// Pure apart from ViewCollector's state; thread-compatible.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/calib/board.hpp"
#include "twinsight/geometry/camera.hpp"

namespace twinsight::calib {

/// What ViewCollector::offer() did with a frame.
enum class Offer : std::uint8_t {
  kTaken,      ///< The board was found and its view kept.
  kNoBoard,    ///< No board in the frame.
  kNotMoved,   ///< Board found, but too close to a view already kept.
  kWrongSize,  ///< The frame's size differs from the first frame's.
};

/// Collects board views frame by frame: the image files and the live stream share it.
/// A view is kept when the board is found and its corners moved on average more than
/// `min_move_px` from every view kept so far (0 keeps every view with a board).
class ViewCollector {
 public:
  ViewCollector(BoardSpec board, double min_move_px);

  Offer offer(const cv::Mat& image, const std::string& name);

  [[nodiscard]] const std::vector<BoardView>& views() const { return views_; }
  [[nodiscard]] cv::Size image_size() const { return size_; }
  [[nodiscard]] const BoardSpec& board() const { return board_; }
  /// Names of the frames offered without a board, in order.
  [[nodiscard]] const std::vector<std::string>& without_board() const { return missed_; }

 private:
  BoardSpec board_;
  double min_move_px_;
  cv::Size size_;
  std::vector<BoardView> views_;
  std::vector<std::string> missed_;
};

enum class CoverageVerdict : std::uint8_t {
  kGood,  ///< Corners seen in every cell of the grid.
  kWarn,  ///< Some cells empty (an image corner, say), but every edge of the image reached.
  kFail,  ///< A whole edge row or column of cells empty: the board never reached that edge,
          ///< where the distortion is strongest.
};

/// Board corners counted over a grid of image cells (cols x rows).
struct Coverage {
  int grid_cols = 0;
  int grid_rows = 0;
  std::vector<int> counts;            ///< Row-major, grid_cols * grid_rows.
  int empty_cells = 0;
  std::vector<std::string> missing;   ///< Empty border cells, e.g. "top-left corner".
  CoverageVerdict verdict = CoverageVerdict::kFail;
};

/// Counts the views' corners over a grid_cols x grid_rows grid of `size`.
Coverage check_coverage(const std::vector<BoardView>& views, cv::Size size, int grid_cols = 6,
                        int grid_rows = 4);

struct IntrinsicsResult {
  geometry::CameraCalibration calibration;  ///< 1x8 rational distortion.
  double rms_px = 0.0;                      ///< Over all corners of all views.
  std::vector<double> view_rms_px;          ///< Per view, in view order.
};

/// Fits the rational model to `views` (at least `min_views`, else CalibError naming how
/// many views there are). Throws CalibError when OpenCV's solver fails or returns a
/// non-finite result.
IntrinsicsResult calibrate_intrinsics(const std::vector<BoardView>& views, cv::Size size,
                                      int min_views = 6);

/// Offers every image file to `collector` in order; throws CalibError naming the file when
/// one cannot be read as an image or its size differs from the first one's.
void offer_images(ViewCollector& collector, const std::vector<std::string>& paths);

/// calibrate_intrinsics() of the collector's views; with fewer than `min_views` the
/// CalibError names the board, how many frames were offered and those without a board.
IntrinsicsResult calibrate_views(const ViewCollector& collector, int offered, int min_views = 6);

/// The image undistorted with `calibration` (same size and camera matrix: straight lines
/// stay straight, the borders show what the lens bends out of the view).
cv::Mat undistorted_preview(const cv::Mat& image, const geometry::CameraCalibration& calibration);

}  // namespace twinsight::calib
