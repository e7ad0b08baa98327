// The recorder: writes frames (lossless PNG) with their time stamps and
// camera pose, and every received heading datagram, to a recording folder
// that is a sequence folder (docs/recording.md, docs/sequence_format.md):
//   meta.yaml, camera.yaml, frames/NNNNNN.png, frames.csv, datagrams.jsonl
//
// Threads: offer_frame() (the pipeline thread) and offer_datagram() (the
// network thread) only copy into one of two bounded queues and return at once;
// when a queue is full the item is dropped and counted (Overflow::kDrop, the
// daemon's mode) -- they never wait for the disk. One writer thread, owned by
// the Recorder, encodes and writes. Before a write would take the folder past
// max_size_mb the recorder stops cleanly: state kFull, files closed, later
// offers refused and counted. An I/O error gives kFailed (logged once).
// offer_*(), state(), counters() are thread-safe; start()/stop() are called by
// the owner (one thread). The constructor throws std::runtime_error naming the
// folder when it cannot be created (start-up); nothing else throws.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <fstream>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "twinsight/core/frame.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/record/recording_config.hpp"

namespace twinsight::record {

enum class RecorderState : std::uint8_t {
  kIdle,       ///< Constructed, not started (or stopped before anything was written).
  kRecording,  ///< Writer running.
  kFull,       ///< Stopped at max_size_mb; files complete and closed.
  kFailed,     ///< An I/O error; files closed as far as possible.
  kStopped,    ///< stop() called; files complete and closed.
};
const char* to_string(RecorderState s);

enum class OfferResult : std::uint8_t {
  kQueued,
  kSkipped,       ///< Not the every_nth_frame-th frame.
  kDropped,       ///< Queue full (counted).
  kNotRecording,  ///< Idle, full, failed or stopped (counted as refused).
};

/// What to do when a queue is full: the daemon drops; offline tools may wait.
enum class Overflow : std::uint8_t { kDrop, kWait };

/// The camera pose of one frame, as frames.csv stores it.
struct FramePose {
  double observer_x_m = 0.0, observer_y_m = 0.0, observer_heading_rad = 0.0;
  double cam_height_m = 0.0, cam_pitch_rad = 0.0, cam_roll_rad = 0.0;
};

/// What meta.yaml says about the recording.
struct RecordingInfo {
  std::string source;            ///< E.g. the source uri.
  std::string config_file;       ///< The daemon's config file.
  std::string calibration_file;  ///< Copied to camera.yaml ("" = none).
  std::vector<int> robot_ids;
};

/// Counters (atomics; each read on its own).
struct RecorderCounters {
  std::uint64_t frames_written = 0;
  std::uint64_t frames_skipped = 0;    ///< every_nth_frame.
  std::uint64_t frames_dropped = 0;    ///< Queue full.
  std::uint64_t frames_refused = 0;    ///< Offered while not recording.
  std::uint64_t datagrams_written = 0;
  std::uint64_t datagrams_dropped = 0; ///< Queue full.
  std::uint64_t datagrams_refused = 0;
  std::uint64_t bytes_written = 0;     ///< Everything written into the folder.
};

/// PARENT/rec-YYYYMMDD-HHMMSS of a CLOCK_REALTIME instant (UTC).
std::string recording_folder_name(const std::string& parent, TimeNs realtime_ns);

class Recorder {
 public:
  /// Creates `folder` (and folder/frames), copies the calibration to camera.yaml and writes
  /// meta.yaml. `folder` must not hold a recording already (frames.csv). Throws
  /// std::runtime_error naming the path on failure.
  Recorder(RecordingConfig cfg, std::string folder, RecordingInfo info,
           Overflow overflow = Overflow::kDrop);
  ~Recorder();  ///< stop().
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Starts the writer thread; state kRecording.
  void start();
  /// Writes what is queued, closes the files, rewrites meta.yaml with the final counts and
  /// joins the writer. Idempotent.
  void stop();

  /// Queues a copy of the frame (image cloned). Thread-safe.
  OfferResult offer_frame(const Frame& frame, const FramePose& pose);
  /// Queues one received datagram. Thread-safe.
  OfferResult offer_datagram(std::span<const std::uint8_t> bytes, TimeNs recv_ns,
                             const std::string& src_address, int src_port, int robot_id);

  [[nodiscard]] RecorderState state() const { return state_.load(std::memory_order_acquire); }
  [[nodiscard]] RecorderCounters counters() const;
  [[nodiscard]] const std::string& folder() const { return folder_; }

 private:
  struct FrameItem {
    Frame frame;
    FramePose pose;
  };
  struct DatagramItem {
    TimeNs recv_ns;
    std::string src_address;
    int src_port;
    int robot_id;
    std::vector<std::uint8_t> bytes;
  };

  void run();
  bool write_frame(const FrameItem& item);       ///< false: not written.
  bool write_datagram(const DatagramItem& item);
  bool fits(std::uint64_t bytes);
  void fail(const std::string& what);
  void close_files();
  void write_meta(bool final_counts);
  template <typename Item>
  OfferResult enqueue(std::deque<Item>& q, std::size_t capacity, Item&& item,
                      std::atomic<std::uint64_t>& dropped);

  RecordingConfig cfg_;
  std::string folder_;
  RecordingInfo info_;
  Overflow overflow_;
  std::string start_time_utc_;
  std::atomic<RecorderState> state_{RecorderState::kIdle};
  std::atomic<bool> accepting_{false};

  std::mutex mutex_;
  std::condition_variable wake_;    ///< Writer: items or stop.
  std::condition_variable space_;   ///< Overflow::kWait producers.
  std::deque<FrameItem> frames_;
  std::deque<DatagramItem> datagrams_;
  bool stop_requested_ = false;
  std::uint64_t frames_offered_ = 0;  ///< Under mutex_ (every_nth_frame).
  std::thread writer_;
  bool stopped_ = false;  ///< Owner thread.

  // Writer thread only (and stop() after the join).
  std::ofstream frames_csv_, datagram_log_;
  int next_frame_ = 0;
  int image_width_ = 0, image_height_ = 0;
  std::uint64_t max_bytes_ = 0;
  std::vector<std::uint8_t> png_;

  std::atomic<std::uint64_t> frames_written_{0}, frames_skipped_{0}, frames_dropped_{0},
      frames_refused_{0}, datagrams_written_{0}, datagrams_dropped_{0}, datagrams_refused_{0},
      bytes_written_{0};
};

}  // namespace twinsight::record
