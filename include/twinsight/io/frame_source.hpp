// A source of camera frames: V4L2 camera, video file, image folder, GStreamer
// pipeline, or the synthetic world. Owned and driven by the capture thread
// (thread-compatible: one thread at a time).
#pragma once
#include <string>

#include "twinsight/core/frame.hpp"
#include "twinsight/core/status.hpp"

namespace twinsight::io {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Opens the device/file. Not ok: the source could not be opened (message names it).
  virtual Status open() = 0;
  /// Blocks until the next frame. kOk: `out` filled (bgr, stamp_ns, seq);
  /// kEndOfStream: a finite source is exhausted; kUnavailable/kIoError: the
  /// source failed or vanished (the capture thread reopens it with backoff).
  virtual Status read(Frame& out) = 0;
  virtual void close() = 0;
  /// Thread-safe (may be called from any thread while read() blocks): asks a
  /// blocked read() to return soon with kUnavailable, so that the capture
  /// thread can stop. Default: no-op (sources whose read() returns within a
  /// frame period need nothing).
  virtual void interrupt() {}
  /// Human-readable name for logs, e.g. "v4l2:/dev/video0".
  [[nodiscard]] virtual std::string describe() const = 0;
};

}  // namespace twinsight::io
