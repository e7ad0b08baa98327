#include "twinsight/calib/intrinsics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace twinsight::calib {
namespace {

/// Mean distance between matching corners of two views of the whole board; infinity when
/// they do not hold the same corners.
double mean_move_px(const BoardView& a, const BoardView& b) {
  if (a.board_m != b.board_m) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t i = 0; i < a.image_px.size(); ++i) {
    sum += std::hypot(a.image_px[i].x - b.image_px[i].x, a.image_px[i].y - b.image_px[i].y);
  }
  return a.image_px.empty() ? 0.0 : sum / static_cast<double>(a.image_px.size());
}

std::string cell_name(int c, int r, int cols, int rows) {
  const char* v = r == 0 ? "top" : r == rows - 1 ? "bottom" : "middle";
  const char* h = c == 0 ? "left" : c == cols - 1 ? "right" : "middle";
  const bool corner = (c == 0 || c == cols - 1) && (r == 0 || r == rows - 1);
  return std::string(v) + "-" + h + (corner ? " corner" : " edge") + " cell (" +
         std::to_string(c) + "," + std::to_string(r) + ")";
}

bool edge_empty(const Coverage& c, bool row, int index) {
  const int n = row ? c.grid_cols : c.grid_rows;
  for (int k = 0; k < n; ++k) {
    const int i = row ? index * c.grid_cols + k : k * c.grid_cols + index;
    if (c.counts[static_cast<std::size_t>(i)] > 0) return false;
  }
  return true;
}

}  // namespace

ViewCollector::ViewCollector(BoardSpec board, double min_move_px)
    : board_(board), min_move_px_(min_move_px) {}

Offer ViewCollector::offer(const cv::Mat& image, const std::string& name) {
  if (size_.empty()) size_ = image.size();
  if (image.size() != size_) return Offer::kWrongSize;
  std::optional<BoardView> view = find_board(image, board_);
  if (!view) {
    missed_.push_back(name);
    return Offer::kNoBoard;
  }
  for (const BoardView& kept : views_) {
    if (mean_move_px(*view, kept) <= min_move_px_) return Offer::kNotMoved;
  }
  view->name = name;
  views_.push_back(std::move(*view));
  return Offer::kTaken;
}

Coverage check_coverage(const std::vector<BoardView>& views, cv::Size size, int grid_cols,
                        int grid_rows) {
  Coverage c;
  c.grid_cols = grid_cols;
  c.grid_rows = grid_rows;
  c.counts.assign(static_cast<std::size_t>(grid_cols * grid_rows), 0);
  for (const BoardView& v : views) {
    for (const cv::Point2f& p : v.image_px) {
      const int col = std::clamp(static_cast<int>(p.x * grid_cols / size.width), 0, grid_cols - 1);
      const int row = std::clamp(static_cast<int>(p.y * grid_rows / size.height), 0, grid_rows - 1);
      ++c.counts[static_cast<std::size_t>(row * grid_cols + col)];
    }
  }
  for (int r = 0; r < grid_rows; ++r) {
    for (int col = 0; col < grid_cols; ++col) {
      if (c.counts[static_cast<std::size_t>(r * grid_cols + col)] > 0) continue;
      ++c.empty_cells;
      const bool border = r == 0 || r == grid_rows - 1 || col == 0 || col == grid_cols - 1;
      if (border) c.missing.push_back(cell_name(col, r, grid_cols, grid_rows));
    }
  }
  const bool an_edge_empty = edge_empty(c, true, 0) || edge_empty(c, true, grid_rows - 1) ||
                             edge_empty(c, false, 0) || edge_empty(c, false, grid_cols - 1);
  c.verdict = an_edge_empty        ? CoverageVerdict::kFail
              : c.empty_cells > 0 ? CoverageVerdict::kWarn
                                  : CoverageVerdict::kGood;
  return c;
}

IntrinsicsResult calibrate_intrinsics(const std::vector<BoardView>& views, cv::Size size,
                                      int min_views) {
  if (static_cast<int>(views.size()) < min_views) {
    throw CalibError("too few views: " + std::to_string(views.size()) +
                     " with the board found, need at least " + std::to_string(min_views));
  }
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const BoardView& v : views) {
    object.push_back(v.board_m);
    image.push_back(v.image_px);
  }
  cv::Mat k, d, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  IntrinsicsResult r;
  try {
    r.rms_px = cv::calibrateCamera(
        object, image, size, k, d, rvecs, tvecs, cv::noArray(), cv::noArray(), per_view,
        cv::CALIB_RATIONAL_MODEL,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-10));
  } catch (const cv::Exception& e) {
    throw CalibError(std::string("calibration failed: ") + e.what());
  }
  if (!std::isfinite(r.rms_px) || !cv::checkRange(k) || !cv::checkRange(d)) {
    throw CalibError("calibration failed: non-finite camera matrix or distortion");
  }
  r.calibration.camera_matrix = cv::Matx33d(k.ptr<double>());
  r.calibration.distortion = d.reshape(1, 1).colRange(0, 8).clone();
  r.calibration.image_width_px = size.width;
  r.calibration.image_height_px = size.height;
  for (int i = 0; i < per_view.rows * per_view.cols; ++i) {
    r.view_rms_px.push_back(per_view.at<double>(i));
  }
  return r;
}

void offer_images(ViewCollector& collector, const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty()) throw CalibError(path + ": cannot read image");
    if (collector.offer(image, path) == Offer::kWrongSize) {
      throw CalibError(path + ": image is " + std::to_string(image.cols) + "x" +
                       std::to_string(image.rows) + ", expected " +
                       std::to_string(collector.image_size().width) + "x" +
                       std::to_string(collector.image_size().height) + " as the first one");
    }
  }
}

IntrinsicsResult calibrate_views(const ViewCollector& collector, int offered, int min_views) {
  const std::vector<BoardView>& views = collector.views();
  if (static_cast<int>(views.size()) < min_views) {
    std::string missed;
    for (const std::string& name : collector.without_board()) {
      missed += (missed.empty() ? "" : ", ") + name;
    }
    throw CalibError("too few views: " + std::to_string(views.size()) + " of " +
                     std::to_string(offered) + " frames show the " +
                     collector.board().describe() + ", need at least " +
                     std::to_string(min_views) +
                     (missed.empty() ? std::string() : "; no board found in: " + missed));
  }
  return calibrate_intrinsics(views, collector.image_size(), min_views);
}

cv::Mat undistorted_preview(const cv::Mat& image, const geometry::CameraCalibration& c) {
  cv::Mat out;
  cv::undistort(image, out, c.camera_matrix, c.distortion, c.camera_matrix);
  return out;
}

}  // namespace twinsight::calib
