// Calibration boards and their detection: a chessboard (inner corners cols x rows) or a
// ChArUco board (squares cols x rows, markers of OpenCV's DICT_4X4_50 in the white squares).
// A detection gives the image points and the board points they belong to (metres, board
// frame: x along the columns, y along the rows, z = 0 on the board).
// Pure; thread-compatible.
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace twinsight::calib {

/// Bad input of a calibration (unreadable image, no board, too few views, a fit that
/// failed); the message names the file or the value.
class CalibError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class BoardKind : std::uint8_t {
  kChessboard,  ///< cols x rows inner corners.
  kCharuco,     ///< cols x rows squares; its inner corners are (cols-1) x (rows-1).
};

/// The board as printed. Plain data.
struct BoardSpec {
  BoardKind kind = BoardKind::kChessboard;
  int cols = 9;                ///< Chessboard: inner corners; ChArUco: squares.
  int rows = 6;
  double square_m = 0.06;      ///< Side of one square.
  double marker_m = 0.045;     ///< ChArUco only: side of one marker.

  /// "9x6" (chessboard) or "charuco:5x7" plus square/marker sizes; throws CalibError on a
  /// malformed `text` (named in the message).
  static BoardSpec parse(const std::string& text, double square_m, double marker_m);
  /// Inner corners the board has (cols * rows for a chessboard).
  [[nodiscard]] int corner_count() const;
  [[nodiscard]] std::string describe() const;
};

/// One view of the board: matching image and board points. Plain data.
struct BoardView {
  std::string name;                      ///< The image file or "frame N" of a stream.
  std::vector<cv::Point2f> image_px;
  std::vector<cv::Point3f> board_m;
};

/// Finds the board in an 8-bit grey or BGR image; nullopt when it is not found (a
/// ChArUco board needs at least 6 of its corners). Chessboard corners are refined to
/// subpixel accuracy.
std::optional<BoardView> find_board(const cv::Mat& image, const BoardSpec& board);

}  // namespace twinsight::calib
