#include "twinsight/calib/board.hpp"

#include <cstdio>

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace twinsight::calib {
namespace {

cv::Mat to_grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

std::optional<BoardView> find_chessboard(const cv::Mat& grey, const BoardSpec& b) {
  BoardView view;
  if (!cv::findChessboardCornersSB(grey, cv::Size(b.cols, b.rows), view.image_px,
                                   cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY)) {
    return std::nullopt;
  }
  for (int j = 0; j < b.rows; ++j) {
    for (int i = 0; i < b.cols; ++i) {
      view.board_m.emplace_back(static_cast<float>(i * b.square_m),
                                static_cast<float>(j * b.square_m), 0.0F);
    }
  }
  return view;
}

std::optional<BoardView> find_charuco(const cv::Mat& grey, const BoardSpec& b) {
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
      b.cols, b.rows, static_cast<float>(b.square_m), static_cast<float>(b.marker_m), dict);
  std::vector<std::vector<cv::Point2f>> markers;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, dict, markers, marker_ids);
  if (marker_ids.empty()) return std::nullopt;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(markers, marker_ids, grey, board, corners, ids);
  if (ids.size() < 6) return std::nullopt;
  BoardView view;
  view.image_px = corners;
  for (const int id : ids) view.board_m.push_back(board->chessboardCorners[id]);
  return view;
}

}  // namespace

BoardSpec BoardSpec::parse(const std::string& text, double square_m, double marker_m) {
  BoardSpec b;
  b.square_m = square_m;
  b.marker_m = marker_m;
  std::string dims = text;
  if (dims.rfind("charuco:", 0) == 0) {
    b.kind = BoardKind::kCharuco;
    dims = dims.substr(8);
  }
  int cols = 0, rows = 0;
  char tail = 0;
  if (std::sscanf(dims.c_str(), "%dx%d%c", &cols, &rows, &tail) != 2 || cols < 2 || rows < 2 ||
      cols > 100 || rows > 100) {
    throw CalibError("board: got '" + text +
                     "', expected COLSxROWS (chessboard inner corners, e.g. 9x6) or "
                     "charuco:COLSxROWS (squares, e.g. charuco:5x7), 2..100 each");
  }
  if (b.kind == BoardKind::kChessboard && cols == rows) {
    throw CalibError("board: got '" + text +
                     "': a square chessboard has no defined orientation, use cols != rows");
  }
  if (!(square_m > 0.0) || (b.kind == BoardKind::kCharuco && !(marker_m > 0.0 &&
                                                               marker_m < square_m))) {
    throw CalibError("board: square " + std::to_string(square_m) + " m, marker " +
                     std::to_string(marker_m) + " m: expected square > 0 and, for ChArUco, " +
                     "0 < marker < square");
  }
  b.cols = cols;
  b.rows = rows;
  return b;
}

int BoardSpec::corner_count() const {
  return kind == BoardKind::kChessboard ? cols * rows : (cols - 1) * (rows - 1);
}

std::string BoardSpec::describe() const {
  const std::string dims = std::to_string(cols) + "x" + std::to_string(rows);
  return kind == BoardKind::kChessboard ? dims + " chessboard (inner corners)"
                                        : "charuco " + dims + " board (squares)";
}

std::optional<BoardView> find_board(const cv::Mat& image, const BoardSpec& board) {
  if (image.empty() || image.depth() != CV_8U) return std::nullopt;
  const cv::Mat grey = to_grey(image);
  return board.kind == BoardKind::kChessboard ? find_chessboard(grey, board)
                                              : find_charuco(grey, board);
}

}  // namespace twinsight::calib
