// The MOTChallenge folder layout: a benchmark folder holds one folder per
// sequence, GT_ROOT/SEQ/ with gt/gt.txt, det/det.txt and seqinfo.ini; a
// tracker's results are RES_ROOT/SEQ.txt; a seqmap file lists sequences (an
// optional header line "name", then one name per line, first field). Pure
// functions over files; thread-compatible. Errors are MotIoError naming the
// file and the line or key.
#pragma once
#include <string>
#include <vector>

namespace twinsight::metrics {

/// Section [Sequence] of a seqinfo.ini. Keys are matched case-insensitively.
struct SeqInfo {
  std::string name;            ///< Key name; empty when absent.
  double frame_rate_hz = 0.0;  ///< Key frameRate (required, > 0).
  int width_px = 0;            ///< Key imWidth (required, > 0).
  int height_px = 0;           ///< Key imHeight (required, > 0).
  int length_frames = 0;       ///< Key seqLength; 0 when absent.
};

/// Parses seqinfo.ini text (`[section]` lines, `key=value` lines, `;` or `#`
/// comments); `name` stands for the file in errors: "NAME: missing key
/// 'frameRate' in [Sequence]", "NAME: key 'imWidth': expected an integer > 0,
/// got 'abc'", "NAME:LINE: expected '[section]' or 'key=value', got '...'".
SeqInfo parse_seqinfo(const std::string& text, const std::string& name);
/// Reads and parses a seqinfo.ini file.
SeqInfo read_seqinfo(const std::string& path);

/// The sequence names of seqmap text, in file order.
std::vector<std::string> parse_seqmap(const std::string& text, const std::string& name);
std::vector<std::string> read_seqmap(const std::string& path);

/// One sequence of a benchmark folder and its result file.
struct SequenceFiles {
  std::string name;
  std::string gt_path;      ///< GT_ROOT/SEQ/gt/gt.txt
  std::string result_path;  ///< RES_ROOT/SEQ.txt
};

/// The sequences of `seqmap_path` when not empty, else every folder of
/// `gt_root` that has gt/gt.txt, sorted by name. Throws MotIoError when a
/// listed ground truth or result file does not exist, or none is found.
std::vector<SequenceFiles> list_sequences(const std::string& gt_root, const std::string& res_root,
                                          const std::string& seqmap_path = {});

/// One sequence of a benchmark folder to track, and where its result goes.
struct TrackingFiles {
  std::string name;
  std::string det_path;      ///< ROOT/SEQ/det/det.txt
  std::string seqinfo_path;  ///< ROOT/SEQ/seqinfo.ini
  std::string result_path;   ///< RES_ROOT/SEQ.txt (not required to exist)
};

/// The sequences of `seqmap_path` when not empty, else every folder of `root`
/// that has det/det.txt, sorted by name. Throws MotIoError when a listed
/// det.txt or seqinfo.ini does not exist, or none is found.
std::vector<TrackingFiles> list_tracking_sequences(const std::string& root,
                                                   const std::string& res_root,
                                                   const std::string& seqmap_path = {});

/// SEQ/seqinfo.ini when `det_path` is SEQ/det/det.txt (the MOTChallenge layout)
/// and that file exists; empty otherwise.
std::string seqinfo_beside(const std::string& det_path);

}  // namespace twinsight::metrics
