// Runs the shared per-frame chain (pipeline::FrameProcessor) offline over a
// recorded or synthetic sequence, one frame after another, feeding the
// broadcast headings as they arrived (headings.csv), and scores it.
// Single-threaded; throws std::runtime_error naming the file on bad input.
#pragma once
#include <vector>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/scorer.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/pipeline/frame_processor.hpp"

namespace twinsight::eval {

struct RunOptions {
  int max_frames = -1;  ///< -1: all.
  bool use_sequence_camera = true;  ///< Calibration and pose from the sequence.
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
