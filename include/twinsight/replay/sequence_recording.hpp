// Turns a sequence folder (e.g. one rendered by `twinsight sim`) into the
// recording twinsightd would have made of it (docs/recording.md): its frames
// with their stamps and camera poses go through record::Recorder, and its
// broadcasts (headings.csv, lost ones dropped) become the NimbRo datagrams the
// simulated robots send (sim::heading_datagrams: bz2 RobotHeading, per-robot
// msg_id and topic counter from 1, one source port per robot), recorded at
// their arrival times. gt.csv is carried over as the recording's labels
// (renumbered when the sequence holds images of some frames only).
// Offline, single-threaded caller (the recorder's writer thread is internal;
// the queues wait instead of dropping). Throws std::runtime_error naming the
// file on bad input.
#pragma once
#include <string>

#include "twinsight/record/recorder.hpp"

namespace twinsight::replay {

struct SequenceRecordingOptions {
  record::RecordingConfig recording;  ///< max_size_mb, every_nth_frame, png_compression.
  bool copy_labels = true;            ///< Write gt.csv (the sequence's truth) beside it.
  int first_source_port = 17101;      ///< Robot i (ascending ids) "sends" from this + i.
};

struct SequenceRecordingResult {
  int frames = 0;             ///< Frames offered (those with an image).
  int messages = 0;           ///< Broadcasts turned into datagrams.
  int datagrams = 0;
  record::RecorderState state = record::RecorderState::kIdle;
  record::RecorderCounters counters;
};

SequenceRecordingResult record_sequence(const std::string& seq_dir, const std::string& rec_dir,
                                        const SequenceRecordingOptions& options = {});

}  // namespace twinsight::replay
