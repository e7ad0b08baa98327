// V4L2 camera: mmap streaming, YUYV or MJPEG, driver time stamps, manual controls.
#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "twinsight/io/sources.hpp"

namespace twinsight::io {
namespace {

int xioctl(int fd, unsigned long req, void* arg) {
  int r = 0;
  do {
    r = ::ioctl(fd, req, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

std::string fourcc_text(std::uint32_t f) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)] = static_cast<char>((f >> (8 * i)) & 0xFF);
  return s;
}

}  // namespace

TimeNs v4l2_stamp_to_monotonic(std::int64_t sec, std::int64_t usec, bool monotonic,
                               TimeNs mono_now_ns, TimeNs real_now_ns) {
  const TimeNs t = sec * 1'000'000'000LL + usec * 1'000LL;
  if (monotonic) return t;
  return t - real_now_ns + mono_now_ns;
}

V4l2Source::V4l2Source(SourceConfig cfg) : cfg_(std::move(cfg)) {}
V4l2Source::~V4l2Source() { close(); }

Status V4l2Source::fail(const std::string& what, int err) {
  Status s = Status::error(err == ENOENT || err == ENODEV || err == ENXIO ? StatusCode::kNotFound
                                                                         : StatusCode::kIoError,
                           describe() + ": " + what + ": " + std::strerror(err));
  close();
  return s;
}

Status V4l2Source::set_control(std::uint32_t id, int value, const char* name) {
  v4l2_control c{};
  c.id = id;
  c.value = value;
  if (xioctl(fd_, VIDIOC_S_CTRL, &c) == -1) {
    // A camera without this control is not fatal: log and go on.
    spdlog::warn("{}: cannot set {} = {}: {}", describe(), name, value, std::strerror(errno));
    return Status::error(StatusCode::kUnavailable, name);
  }
  return Status::ok();
}

Status V4l2Source::open() {
  close();
  interrupted_.store(false);
  fd_ = ::open(cfg_.target.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail("cannot open device", errno);

  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) == -1) return fail("VIDIOC_QUERYCAP (not a V4L2 device?)", errno);
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) return fail("not a video capture device", ENODEV);
  if (!(caps & V4L2_CAP_STREAMING)) return fail("no streaming I/O", ENOTSUP);

  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(cfg_.width_px);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(cfg_.height_px);
  fmt.fmt.pix.pixelformat =
      cfg_.pixel_format == PixelFormat::kMjpeg ? V4L2_PIX_FMT_MJPEG : V4L2_PIX_FMT_YUYV;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) == -1) return fail("VIDIOC_S_FMT", errno);
  fourcc_ = fmt.fmt.pix.pixelformat;
  if (fourcc_ != V4L2_PIX_FMT_MJPEG && fourcc_ != V4L2_PIX_FMT_YUYV) {
    return fail("driver chose unsupported pixel format " + fourcc_text(fourcc_), ENOTSUP);
  }
  width_ = static_cast<int>(fmt.fmt.pix.width);
  height_ = static_cast<int>(fmt.fmt.pix.height);
  if (width_ != cfg_.width_px || height_ != cfg_.height_px) {
    spdlog::warn("{}: asked for {}x{}, driver gives {}x{}", describe(), cfg_.width_px,
                 cfg_.height_px, width_, height_);
  }

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(cfg_.fps_hz);
  if (xioctl(fd_, VIDIOC_S_PARM, &parm) == -1) {
    spdlog::warn("{}: cannot set {} fps: {}", describe(), cfg_.fps_hz, std::strerror(errno));
  }

  // Controls: auto modes off unless asked for (stable colours for segmentation).
  const CameraControls& k = cfg_.controls;
  (void)set_control(V4L2_CID_EXPOSURE_AUTO,
                    k.exposure_auto ? V4L2_EXPOSURE_APERTURE_PRIORITY : V4L2_EXPOSURE_MANUAL,
                    "exposure_auto");
  if (!k.exposure_auto && k.exposure_100us >= 0) {
    (void)set_control(V4L2_CID_EXPOSURE_ABSOLUTE, k.exposure_100us, "exposure_100us");
  }
  if (k.gain >= 0) (void)set_control(V4L2_CID_GAIN, k.gain, "gain");
  (void)set_control(V4L2_CID_AUTO_WHITE_BALANCE, k.white_balance_auto ? 1 : 0,
                    "white_balance_auto");
  if (!k.white_balance_auto && k.white_balance_temperature_k >= 0) {
    (void)set_control(V4L2_CID_WHITE_BALANCE_TEMPERATURE, k.white_balance_temperature_k,
                      "white_balance_temperature_k");
  }

  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(cfg_.buffer_count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) == -1) return fail("VIDIOC_REQBUFS (mmap)", errno);
  if (req.count < 2) return fail("driver gave fewer than 2 buffers", ENOMEM);
  buffers_.resize(req.count);
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) == -1) return fail("VIDIOC_QUERYBUF", errno);
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail("mmap", errno);
    buffers_[i] = {p, b.length};
    if (xioctl(fd_, VIDIOC_QBUF, &b) == -1) return fail("VIDIOC_QBUF", errno);
  }
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) == -1) return fail("VIDIOC_STREAMON", errno);
  streaming_ = true;
  spdlog::info("{}: streaming {}x{} {} at {} fps, {} buffers", describe(), width_, height_,
               fourcc_text(fourcc_), cfg_.fps_hz, buffers_.size());
  return Status::ok();
}

Status V4l2Source::read(Frame& out) {
  if (fd_ < 0 || !streaming_) return Status::error(StatusCode::kUnavailable, describe() + ": not open");
  // Poll in short slices so that interrupt() takes effect quickly.
  constexpr int kSliceMs = 50;
  int waited_ms = 0;
  for (;;) {
    if (interrupted_.load()) return Status::error(StatusCode::kUnavailable, describe() + ": interrupted");
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, kSliceMs);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return Status::error(StatusCode::kIoError, describe() + ": poll: " + std::strerror(errno));
    if (r > 0) {
      if (pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) {
        return Status::error(StatusCode::kUnavailable, describe() + ": device error or unplugged");
      }
      break;
    }
    waited_ms += kSliceMs;
    if (waited_ms >= cfg_.read_timeout_ms) {
      return Status::error(StatusCode::kIoError, describe() + ": no frame for " +
                                                     std::to_string(waited_ms) + " ms");
    }
  }
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &b) == -1) {
    if (errno == EAGAIN) return Status::error(StatusCode::kIoError, describe() + ": spurious wake-up");
    return Status::error(StatusCode::kUnavailable, describe() + ": VIDIOC_DQBUF: " + std::strerror(errno));
  }
  const TimeNs stamp = v4l2_stamp_to_monotonic(
      b.timestamp.tv_sec, b.timestamp.tv_usec,
      (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC,
      monotonic_now(), realtime_now());
  Status st = Status::ok();
  if (b.index >= buffers_.size() || (b.flags & V4L2_BUF_FLAG_ERROR)) {
    st = Status::error(StatusCode::kIoError, describe() + ": corrupt buffer");
  } else {
    const auto* data = static_cast<const std::uint8_t*>(buffers_[b.index].start);
    if (fourcc_ == V4L2_PIX_FMT_YUYV) {
      if (b.bytesused < static_cast<std::uint32_t>(width_ * height_ * 2)) {
        st = Status::error(StatusCode::kIoError, describe() + ": short YUYV frame");
      } else {
        const cv::Mat yuyv(height_, width_, CV_8UC2, const_cast<std::uint8_t*>(data));
        cv::cvtColor(yuyv, out.bgr, cv::COLOR_YUV2BGR_YUYV);
      }
    } else {
      const cv::Mat jpeg(1, static_cast<int>(b.bytesused), CV_8UC1, const_cast<std::uint8_t*>(data));
      out.bgr = cv::imdecode(jpeg, cv::IMREAD_COLOR);
      if (out.bgr.empty()) st = Status::error(StatusCode::kIoError, describe() + ": bad MJPEG frame");
    }
  }
  if (xioctl(fd_, VIDIOC_QBUF, &b) == -1) {
    return Status::error(StatusCode::kUnavailable, describe() + ": VIDIOC_QBUF: " + std::strerror(errno));
  }
  if (!st.is_ok()) return st;
  out.stamp_ns = stamp;
  // The driver's count of frames since STREAMON: the frames it dropped (no free buffer) and
  // the corrupt ones refused above leave gaps, which the capture thread counts.
  out.seq = b.sequence;
  return Status::ok();
}

void V4l2Source::close() {
  if (fd_ >= 0 && streaming_) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  streaming_ = false;
  for (const Buffer& b : buffers_) {
    if (b.start != nullptr) ::munmap(b.start, b.length);
  }
  buffers_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace twinsight::io
