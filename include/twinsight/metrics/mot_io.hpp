// MOTChallenge text files: `frame, id, bb_left, bb_top, bb_width, bb_height,
// conf, x, y, z` (MOT15, 2D: x y z are -1) or, for MOT16/17 ground truth,
// `frame, id, left, top, width, height, consider, class, visibility`.
// Frames count from 1; boxes in pixels. Pure functions; thread-compatible.
// Readers throw MotIoError naming the file and line (offline/start-up use).
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace twinsight::metrics {

class MotIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One line of a MOTChallenge file.
struct MotRow {
  int frame = 0;            ///< From 1.
  int id = -1;              ///< Track / object id; -1 in detection files.
  double left_px = 0.0;
  double top_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
  double conf = -1.0;       ///< Detection score; in MOT16/17 gt the "consider" flag (0 = ignore).
  int object_class = -1;    ///< MOT16/17 gt class (1 = pedestrian); -1 when absent (MOT15).
  double visibility = -1.0; ///< MOT16/17 gt visibility in [0, 1]; -1 when absent.
  int columns = 10;         ///< Columns on the line it was parsed from.
};

enum class GtFormat : std::uint8_t {
  kAuto,   ///< kMot16 when every line has exactly 9 columns (MOT16/17 gt), else kMot15.
  kMot15,  ///< Every row is a target (columns 7..10 unused).
  kMot16,  ///< MOT16/17: consider flag, class, visibility columns.
};

/// Parses MOTChallenge text (comma or whitespace separated, 6..10 columns).
/// `name` stands for the file in error messages.
std::vector<MotRow> parse_mot(const std::string& text, const std::string& name);
/// Reads a file; throws MotIoError when it cannot be opened or parsed.
std::vector<MotRow> read_mot_file(const std::string& path);
/// MOTChallenge result format: `frame,id,left,top,width,height,conf,-1,-1,-1`.
std::string format_mot(const std::vector<MotRow>& rows);
/// Writes format_mot(rows); throws MotIoError on failure.
void write_mot_file(const std::string& path, const std::vector<MotRow>& rows);

/// Resolves kAuto for a ground-truth file.
GtFormat detect_gt_format(const std::vector<MotRow>& gt);

}  // namespace twinsight::metrics
