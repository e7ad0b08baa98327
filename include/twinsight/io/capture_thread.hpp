// The capture thread: owns a FrameSource, reads frames, stamps those the
// source left unstamped, pushes them into the frame queue (newest wins), and
// reopens a failed or vanished source with exponential backoff. It also counts the frames the
// source skipped before the daemon saw them: holes in Frame::seq (io/seq_gaps.hpp).
//
// Threading: the object is created, started and stopped by one controlling
// thread; the source is touched only by the capture thread it starts; all
// getters (state, counters) are thread-safe.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "twinsight/core/frame.hpp"
#include "twinsight/core/status.hpp"
#include "twinsight/io/frame_source.hpp"
#include "twinsight/io/seq_gaps.hpp"
#include "twinsight/io/source_config.hpp"
#include "twinsight/io/spsc_queue.hpp"

namespace twinsight::io {

enum class CaptureState : std::uint8_t {
  kIdle,       ///< Not started.
  kOpening,    ///< First open in progress.
  kStreaming,  ///< Frames flowing.
  kReopening,  ///< The source failed; waiting for the backoff, then reopening.
  kEnded,      ///< Finite source ended with on_end: stop, or stop() was called.
};
const char* to_string(CaptureState s);

struct CaptureOptions {
  EndAction on_end = EndAction::kReopen;
  int reopen_initial_ms = 100;  ///< First reopen delay; doubles per consecutive failure.
  int reopen_max_ms = 5000;     ///< Backoff ceiling.
};
CaptureOptions capture_options(const SourceConfig& cfg);

class CaptureThread {
 public:
  /// `queue` must outlive this object; this thread is its only producer.
  CaptureThread(std::unique_ptr<FrameSource> source, SpscQueue<Frame>& queue,
                CaptureOptions options);
  ~CaptureThread();  ///< Stops and joins.
  CaptureThread(const CaptureThread&) = delete;
  CaptureThread& operator=(const CaptureThread&) = delete;

  /// Opens the source on the calling thread (start-up: lets the caller fail
  /// with exit code 2). Call before start(); optional.
  Status open_now();
  /// Starts the thread (opens the source first unless open_now() succeeded).
  void start();
  /// Asks the thread to stop (interrupts a blocked read, cuts a backoff
  /// short), joins it and closes the queue. Idempotent.
  void stop();

  [[nodiscard]] CaptureState state() const { return state_.load(); }
  [[nodiscard]] std::uint64_t frames() const { return frames_.load(); }        ///< Pushed.
  [[nodiscard]] std::uint64_t read_failures() const { return read_failures_.load(); }
  [[nodiscard]] std::uint64_t open_failures() const { return open_failures_.load(); }
  [[nodiscard]] std::uint64_t reopens() const { return reopens_.load(); }      ///< Successful.
  [[nodiscard]] std::uint64_t ends() const { return ends_.load(); }            ///< End of stream seen.
  /// Sequence numbers missing between consecutive frames read (frames the source skipped
  /// before the daemon saw them: Frame::seq jump - 1, summed). Not counted across a (re)open.
  [[nodiscard]] std::uint64_t seq_gaps() const { return seq_gaps_.load(); }
  /// Frames whose seq went backwards or repeated within one open (restart, wrap): no gap.
  [[nodiscard]] std::uint64_t seq_restarts() const { return seq_restarts_.load(); }
  /// Last error message (for logs), thread-safe copy.
  [[nodiscard]] std::string last_error() const;
  [[nodiscard]] const std::string& describe() const { return name_; }

 private:
  void run();
  /// Sleeps up to `ms` unless stop() is called; returns false when stopping.
  bool sleep_ms(int ms);
  void set_error(std::string msg);

  std::unique_ptr<FrameSource> source_;
  SpscQueue<Frame>& queue_;
  CaptureOptions options_;
  std::string name_;
  std::thread thread_;
  bool opened_ = false;  // controlling thread before start(), then capture thread.
  SeqGapCounter seq_gap_counter_;  // capture thread only.

  std::atomic<CaptureState> state_{CaptureState::kIdle};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> read_failures_{0};
  std::atomic<std::uint64_t> open_failures_{0};
  std::atomic<std::uint64_t> reopens_{0};
  std::atomic<std::uint64_t> ends_{0};
  std::atomic<std::uint64_t> seq_gaps_{0};
  std::atomic<std::uint64_t> seq_restarts_{0};

  mutable std::mutex mu_;  // guards last_error_ and the backoff sleep
  std::condition_variable cv_;
  std::string last_error_;
};

}  // namespace twinsight::io
