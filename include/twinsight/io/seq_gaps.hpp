// Sequence-gap counting for the capture thread: frames a source skipped before the daemon saw
// them (LiveSim's paced skips, a V4L2 driver's drops) leave holes in Frame::seq. Per frame
// read, the count of sequence numbers missing since the previous frame (jump - 1). A seq that
// goes backwards or repeats (the source restarted, reconnected or wrapped) is not a gap: the
// baseline is reset to it and the step is reported as a restart.
//
// Plain class, thread-compatible: owned by the capture thread (io/capture_thread.hpp), which
// keeps the totals in its thread-safe atomic counters.
#pragma once
#include <cstdint>
#include <optional>

namespace twinsight::io {

enum class SeqStep : std::uint8_t {
  kFirst,    ///< No baseline (first frame, or after reset()): no gap.
  kForward,  ///< seq > previous: `gaps` = seq - previous - 1 (0 when consecutive).
  kRestart,  ///< seq <= previous (restart, reconnect, wrap, repeat): no gap; baseline reset.
};

struct SeqObservation {
  SeqStep step = SeqStep::kFirst;
  std::uint64_t gaps = 0;  ///< Sequence numbers missing before this frame.
};

class SeqGapCounter {
 public:
  /// Records `seq` (the frame just read) as the new baseline; returns what it says.
  SeqObservation observe(std::uint64_t seq);
  /// Forgets the baseline: the next frame is a first frame (call when the source is (re)opened).
  void reset() { previous_.reset(); }

 private:
  std::optional<std::uint64_t> previous_;  ///< Empty: no frame since construction or reset().
};

}  // namespace twinsight::io
