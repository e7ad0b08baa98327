// Video file, image folder and GStreamer sources through OpenCV.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twinsight/io/sources.hpp"

namespace twinsight::io {
namespace {

/// Sleeps until the next frame is due when pacing at `fps` (> 0).
void pace(double fps, TimeNs& next_due_ns) {
  if (fps <= 0.0) return;
  const TimeNs period = from_seconds(1.0 / fps);
  const TimeNs now = monotonic_now();
  if (next_due_ns == 0 || now - next_due_ns > period * 4) next_due_ns = now;  // (re)start
  if (next_due_ns > now) std::this_thread::sleep_for(std::chrono::nanoseconds(next_due_ns - now));
  next_due_ns += period;
}

/// Makes `m` 8-bit BGR in place.
bool to_bgr(cv::Mat& m) {
  if (m.empty()) return false;
  if (m.depth() != CV_8U) m.convertTo(m, CV_8U);
  if (m.channels() == 1) {
    cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  } else if (m.channels() == 4) {
    cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  }
  return m.channels() == 3;
}

bool is_image_name(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* const kExt[] = {".png", ".jpg", ".jpeg", ".bmp", ".ppm",
                                     ".pgm", ".tif", ".tiff"};
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* e) { return ext == e; });
}

}  // namespace

// ---- video file ----------------------------------------------------------------

VideoFileSource::VideoFileSource(std::string path, double playback_fps)
    : path_(std::move(path)), playback_fps_(playback_fps) {}

Status VideoFileSource::open() {
  close();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec)) {
    return Status::error(StatusCode::kNotFound, describe() + ": no such file");
  }
  // FFmpeg only: CAP_ANY would also probe GStreamer, DC1394 and image sequences.
  if (!cap_.open(path_, cv::CAP_FFMPEG) || !cap_.isOpened()) {
    return Status::error(StatusCode::kIoError, describe() + ": cannot decode video");
  }
  seq_ = 0;
  next_due_ns_ = 0;
  return Status::ok();
}

Status VideoFileSource::read(Frame& out) {
  if (!cap_.isOpened()) return Status::error(StatusCode::kUnavailable, describe() + ": not open");
  pace(playback_fps_, next_due_ns_);
  cv::Mat m;
  if (!cap_.read(m) || m.empty()) {
    return Status::error(StatusCode::kEndOfStream, describe() + ": end of video");
  }
  if (!to_bgr(m)) return Status::error(StatusCode::kIoError, describe() + ": bad frame format");
  out.bgr = std::move(m);
  out.stamp_ns = monotonic_now();
  out.seq = seq_++;
  return Status::ok();
}

void VideoFileSource::close() {
  if (cap_.isOpened()) cap_.release();
}

// ---- image folder --------------------------------------------------------------

ImageFolderSource::ImageFolderSource(std::string dir, double playback_fps)
    : dir_(std::move(dir)), playback_fps_(playback_fps) {}

Status ImageFolderSource::open() {
  namespace fs = std::filesystem;
  files_.clear();
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) {
    return Status::error(StatusCode::kNotFound, describe() + ": no such directory");
  }
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && is_image_name(it->path())) files_.push_back(it->path().string());
  }
  if (ec) return Status::error(StatusCode::kIoError, describe() + ": " + ec.message());
  if (files_.empty()) return Status::error(StatusCode::kNotFound, describe() + ": no images");
  std::sort(files_.begin(), files_.end());
  next_ = 0;
  seq_ = 0;
  next_due_ns_ = 0;
  return Status::ok();
}

Status ImageFolderSource::read(Frame& out) {
  while (next_ < files_.size()) {
    const std::string& f = files_[next_++];
    cv::Mat m = cv::imread(f, cv::IMREAD_COLOR);
    if (!to_bgr(m)) {
      ++skipped_;
      continue;
    }
    pace(playback_fps_, next_due_ns_);
    out.bgr = std::move(m);
    out.stamp_ns = monotonic_now();
    out.seq = seq_++;
    return Status::ok();
  }
  return Status::error(StatusCode::kEndOfStream, describe() + ": no more images");
}

void ImageFolderSource::close() { next_ = files_.size(); }

// ---- GStreamer -----------------------------------------------------------------

GstreamerSource::GstreamerSource(std::string pipeline) : pipeline_(std::move(pipeline)) {}

Status GstreamerSource::open() {
  close();
  if (!cap_.open(pipeline_, cv::CAP_GSTREAMER) || !cap_.isOpened()) {
    return Status::error(StatusCode::kUnavailable,
                         describe() + ": cannot start the pipeline (OpenCV/GStreamer refused it)");
  }
  seq_ = 0;
  return Status::ok();
}

Status GstreamerSource::read(Frame& out) {
  if (!cap_.isOpened()) return Status::error(StatusCode::kUnavailable, describe() + ": not open");
  cv::Mat m;
  if (!cap_.read(m) || m.empty()) {
    return Status::error(StatusCode::kEndOfStream, describe() + ": pipeline ended or failed");
  }
  if (!to_bgr(m)) return Status::error(StatusCode::kIoError, describe() + ": bad frame format");
  out.bgr = std::move(m);
  out.stamp_ns = monotonic_now();
  out.seq = seq_++;
  return Status::ok();
}

void GstreamerSource::close() {
  if (cap_.isOpened()) cap_.release();
}

}  // namespace twinsight::io
