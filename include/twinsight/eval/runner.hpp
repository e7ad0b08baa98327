// Runs the shared per-frame chain (pipeline::FrameProcessor) offline over a
// recorded or synthetic sequence, one frame after another, feeding the
// broadcast headings as they arrived (headings.csv), and scores it.
// Single-threaded; throws std::runtime_error naming the file on bad input.
#pragma once
#include <functional>
#include <vector>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/scorer.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/pipeline/frame_processor.hpp"

namespace twinsight::eval {

/// Median and q-quantile (q in [0, 1]) of `v`; 0 for an empty vector.
double median(std::vector<double> v);
double percentile(std::vector<double> v, double q);

/// The team of a sequence: the robot ids of its ground truth less its opponents, ascending.
std::vector<int> team_of(const dataset::Sequence& seq);

/// What differs between a sequence's team and the identifier's configured
/// robot_ids, as one sentence ("" when they agree or none are configured):
/// teammates the config leaves unidentifiable, configured ids not in the sequence.
std::string team_mismatch(const std::vector<int>& team, const std::vector<int>& configured);

/// The camera pose a sequence recorded for one frame.
geometry::CameraPose camera_pose_of(const dataset::FrameInfo& f);

/// Replays a sequence's broadcasts into a heading store in arrival order
/// (headings.csv is grouped per frame, not sorted; lost ones are dropped).
class HeadingFeed {
 public:
  explicit HeadingFeed(const dataset::Sequence& seq);
  /// Adds every broadcast received at or before `t` that was not added yet.
  void feed_until(TimeNs t, net::HeadingStore& store);

 private:
  std::vector<dataset::HeadingRecord> arrivals_;
  std::size_t next_ = 0;
};

struct RunOptions {
  int max_frames = -1;  ///< -1: all.
  bool use_sequence_camera = true;  ///< Calibration and pose from the sequence.
  /// The image of frame i, asked for in frame order 0, 1, ...; empty = the sequence's
  /// frames/ (a renderer that makes the images again instead of reading them).
  std::function<cv::Mat(int frame)> frame_image;
  /// Called before each frame with its stamp (replay paces real time here); may be empty.
  std::function<void(TimeNs stamp_ns)> before_frame;
  /// Called after each frame with its output (replay writes its results here); may be empty.
  std::function<void(int frame, const pipeline::FrameOutput& out,
                     const pipeline::FrameProcessor& proc)>
      on_frame;
};

struct RunResult {
  Table1 table;
  metrics::SequenceReport mot;
  std::vector<double> frame_ms;  ///< Whole chain per frame (excluding image loading).
  [[nodiscard]] double median_frame_ms() const;
};

RunResult run_sequence(const dataset::Sequence& seq, pipeline::ProcessorConfig cfg,
                       const net::HeadingStoreConfig& heading_cfg, const ScoreOptions& score,
                       const RunOptions& run);

}  // namespace twinsight::eval
