// Concrete frame sources. Each is owned and driven by one thread at a time
// (thread-compatible) except interrupt(), which is thread-safe.
// Stamps: CLOCK_MONOTONIC ns (V4L2: the driver's buffer time stamp, converted
// when the driver reports wall-clock time; others: the time read() got the frame).
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "twinsight/io/frame_source.hpp"
#include "twinsight/io/source_config.hpp"

namespace twinsight::io {

/// A video file through cv::VideoCapture (FFmpeg backend). Finite: kEndOfStream at the end.
class VideoFileSource final : public FrameSource {
 public:
  VideoFileSource(std::string path, double playback_fps);
  Status open() override;
  Status read(Frame& out) override;
  void close() override;
  [[nodiscard]] std::string describe() const override { return "file:" + path_; }

 private:
  std::string path_;
  double playback_fps_;
  cv::VideoCapture cap_;
  std::uint64_t seq_ = 0;
  TimeNs next_due_ns_ = 0;
};

/// Images in a folder (png, jpg, jpeg, bmp, ppm, pgm, tif, tiff), sorted by
/// file name. Unreadable images are skipped and counted. Finite.
class ImageFolderSource final : public FrameSource {
 public:
  ImageFolderSource(std::string dir, double playback_fps);
  Status open() override;
  Status read(Frame& out) override;
  void close() override;
  [[nodiscard]] std::string describe() const override { return "folder:" + dir_; }
  [[nodiscard]] std::uint64_t skipped() const { return skipped_; }
  [[nodiscard]] std::size_t image_count() const { return files_.size(); }

 private:
  std::string dir_;
  double playback_fps_;
  std::vector<std::string> files_;
  std::size_t next_ = 0;
  std::uint64_t seq_ = 0;
  std::uint64_t skipped_ = 0;
  TimeNs next_due_ns_ = 0;
};

/// A GStreamer pipeline string ending in appsink, through cv::VideoCapture
/// (CAP_GSTREAMER). OpenCV cannot tell end-of-stream from failure, so a
/// failed read reports kEndOfStream (the capture thread's on_end decides).
class GstreamerSource final : public FrameSource {
 public:
  explicit GstreamerSource(std::string pipeline);
  Status open() override;
  Status read(Frame& out) override;
  void close() override;
  [[nodiscard]] std::string describe() const override { return "gst:" + pipeline_; }

 private:
  std::string pipeline_;
  cv::VideoCapture cap_;
  std::uint64_t seq_ = 0;
};

/// A V4L2 camera: mmap streaming, YUYV or MJPEG, controls from config. Frame::seq is the
/// driver's buffer sequence (v4l2_buffer.sequence: from 0 at each open, gaps where the driver
/// dropped frames); the other sources number the frames they deliver 0, 1, 2, ...
class V4l2Source final : public FrameSource {
 public:
  explicit V4l2Source(SourceConfig cfg);
  ~V4l2Source() override;
  V4l2Source(const V4l2Source&) = delete;
  V4l2Source& operator=(const V4l2Source&) = delete;
  Status open() override;
  Status read(Frame& out) override;
  void close() override;
  void interrupt() override { interrupted_.store(true); }
  [[nodiscard]] std::string describe() const override { return "v4l2:" + cfg_.target; }

 private:
  Status fail(const std::string& what, int err);
  Status set_control(std::uint32_t id, int value, const char* name);
  SourceConfig cfg_;
  int fd_ = -1;
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  std::vector<Buffer> buffers_;
  bool streaming_ = false;
  std::uint32_t fourcc_ = 0;
  int width_ = 0;
  int height_ = 0;
  std::atomic<bool> interrupted_{false};
};

/// Converts a V4L2 buffer time stamp to CLOCK_MONOTONIC ns. `monotonic` is
/// true when the driver flagged V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC; otherwise
/// the stamp is wall-clock time and is shifted by (mono_now - real_now).
/// Pure.
TimeNs v4l2_stamp_to_monotonic(std::int64_t sec, std::int64_t usec, bool monotonic,
                               TimeNs mono_now_ns, TimeNs real_now_ns);

}  // namespace twinsight::io
