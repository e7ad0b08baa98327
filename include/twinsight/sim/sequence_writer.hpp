// Writes a rendered sequence in the format of docs/sequence_format.md:
// meta.yaml, camera.yaml, scenario.yaml (when given), frames/NNNNNN.png,
// frames.csv, gt.csv, headings.csv.
// Offline only; throws std::runtime_error naming the file on I/O errors.
// Thread-compatible.
#pragma once
#include <cstdint>
#include <fstream>
#include <string>

#include "twinsight/sim/world.hpp"

namespace twinsight::sim {

struct SequenceWriterOptions {
  int every_frames = 1;  ///< Write the image of every n-th frame only (CSV rows: all frames).
  bool write_images = true;
  /// The scenario file's text (a randomized draw's YAML), written as scenario.yaml so
  /// the sequence can be read and re-rendered; empty = none written.
  std::string scenario_yaml;
};

class SequenceWriter {
 public:
  /// Creates `dir` (and dir/frames), writes meta.yaml and camera.yaml.
  SequenceWriter(const std::string& dir, const World& world, std::uint64_t seed,
                 const SequenceWriterOptions& options = {});
  void write(const SimFrame& frame);
  /// Flushes and closes the CSV files (also done by the destructor).
  void close();
  ~SequenceWriter();
  SequenceWriter(const SequenceWriter&) = delete;
  SequenceWriter& operator=(const SequenceWriter&) = delete;

 private:
  std::string dir_;
  SequenceWriterOptions options_;
  std::ofstream frames_, gt_, headings_;
};

/// The gt.csv row of one robot (no newline), as written by SequenceWriter.
std::string gt_row(int frame, const SimRobotTruth& t);

}  // namespace twinsight::sim
