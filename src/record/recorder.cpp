#include "twinsight/record/recorder.hpp"

#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "twinsight/core/paths.hpp"
#include "twinsight/record/datagram_log.hpp"

namespace twinsight::record {
namespace fs = std::filesystem;

namespace {
constexpr const char* kFramesHeader =
    "frame,stamp_ns,observer_x_m,observer_y_m,observer_heading_rad,cam_height_m,cam_pitch_rad,"
    "cam_roll_rad,source_seq";

std::string utc_text(TimeNs realtime_ns, const char* format) {
  const std::time_t t = static_cast<std::time_t>(realtime_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

/// A YAML double-quoted scalar.
std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}
}  // namespace

const char* to_string(RecorderState s) {
  switch (s) {
    case RecorderState::kIdle: return "idle";
    case RecorderState::kRecording: return "recording";
    case RecorderState::kFull: return "full";
    case RecorderState::kFailed: return "failed";
    case RecorderState::kStopped: return "stopped";
  }
  return "?";
}

std::string recording_folder_name(const std::string& parent, TimeNs realtime_ns) {
  return parent + "/rec-" + utc_text(realtime_ns, "%Y%m%d-%H%M%S");
}

Recorder::Recorder(RecordingConfig cfg, std::string folder, RecordingInfo info, Overflow overflow)
    : cfg_(std::move(cfg)),
      folder_(std::move(folder)),
      info_(std::move(info)),
      overflow_(overflow),
      start_time_utc_(utc_text(realtime_now(), "%Y-%m-%dT%H:%M:%SZ")),
      max_bytes_(static_cast<std::uint64_t>(cfg_.max_size_mb * 1024.0 * 1024.0)) {
  std::error_code ec;
  if (fs::exists(folder_ + "/frames.csv", ec)) {
    throw std::runtime_error(folder_ + ": already holds a recording (frames.csv)");
  }
  fs::create_directories(folder_ + "/frames", ec);
  if (ec) throw std::runtime_error(folder_ + ": cannot create recording folder: " + ec.message());
  if (!info_.calibration_file.empty()) {
    const std::string calib = resolve_data_path(info_.calibration_file);
    fs::copy_file(calib, folder_ + "/camera.yaml", fs::copy_options::overwrite_existing, ec);
    if (ec) throw std::runtime_error(calib + ": cannot copy to " + folder_ + "/camera.yaml: " +
                                     ec.message());
    bytes_written_ += fs::file_size(folder_ + "/camera.yaml", ec);
  }
  write_meta(false);
  frames_csv_.open(folder_ + "/frames.csv");
  datagram_log_.open(folder_ + "/" + kDatagramLogName);
  if (!frames_csv_ || !datagram_log_) {
    throw std::runtime_error(folder_ + ": cannot create frames.csv / " + kDatagramLogName);
  }
  frames_csv_ << kFramesHeader << '\n';
  bytes_written_ += std::char_traits<char>::length(kFramesHeader) + 1;
}

Recorder::~Recorder() { stop(); }

void Recorder::start() {
  if (writer_.joinable() || stopped_) return;
  state_.store(RecorderState::kRecording, std::memory_order_release);
  accepting_.store(true, std::memory_order_release);
  writer_ = std::thread([this] { run(); });
}

void Recorder::stop() {
  if (stopped_) return;
  stopped_ = true;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
  }
  wake_.notify_all();
  space_.notify_all();
  if (writer_.joinable()) writer_.join();
  accepting_.store(false, std::memory_order_release);
  close_files();
  const RecorderState s = state();
  if (s == RecorderState::kRecording || s == RecorderState::kIdle) {
    state_.store(RecorderState::kStopped, std::memory_order_release);
  }
  write_meta(true);
}

template <typename Item>
OfferResult Recorder::enqueue(std::deque<Item>& q, std::size_t capacity, Item&& item,
                              std::atomic<std::uint64_t>& dropped) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (overflow_ == Overflow::kWait) {
      space_.wait(lock, [&] {
        return q.size() < capacity || stop_requested_ || !accepting_.load();
      });
      if (stop_requested_ || !accepting_.load()) return OfferResult::kNotRecording;
    } else if (q.size() >= capacity) {
      dropped.fetch_add(1, std::memory_order_relaxed);
      return OfferResult::kDropped;
    }
    q.push_back(std::move(item));
  }
  wake_.notify_one();
  return OfferResult::kQueued;
}

OfferResult Recorder::offer_frame(const Frame& frame, const FramePose& pose) {
  if (!accepting_.load(std::memory_order_acquire)) {
    frames_refused_.fetch_add(1, std::memory_order_relaxed);
    return OfferResult::kNotRecording;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t n = frames_offered_++;
    if (n % static_cast<std::uint64_t>(cfg_.every_nth_frame) != 0) {
      frames_skipped_.fetch_add(1, std::memory_order_relaxed);
      return OfferResult::kSkipped;
    }
    if (overflow_ == Overflow::kDrop &&
        frames_.size() >= static_cast<std::size_t>(cfg_.queue_capacity_frames)) {
      frames_dropped_.fetch_add(1, std::memory_order_relaxed);
      return OfferResult::kDropped;  // before the clone: dropping costs nothing
    }
  }
  FrameItem item{Frame{frame.bgr.clone(), frame.stamp_ns, frame.seq}, pose};
  const OfferResult r = enqueue(frames_, static_cast<std::size_t>(cfg_.queue_capacity_frames),
                                std::move(item), frames_dropped_);
  if (r == OfferResult::kNotRecording) frames_refused_.fetch_add(1, std::memory_order_relaxed);
  return r;
}

OfferResult Recorder::offer_datagram(std::span<const std::uint8_t> bytes, TimeNs recv_ns,
                                     const std::string& src_address, int src_port,
                                     int robot_id) {
  if (!accepting_.load(std::memory_order_acquire)) {
    datagrams_refused_.fetch_add(1, std::memory_order_relaxed);
    return OfferResult::kNotRecording;
  }
  DatagramItem item{recv_ns, src_address, src_port, robot_id,
                    std::vector<std::uint8_t>(bytes.begin(), bytes.end())};
  const OfferResult r = enqueue(datagrams_,
                                static_cast<std::size_t>(cfg_.queue_capacity_datagrams),
                                std::move(item), datagrams_dropped_);
  if (r == OfferResult::kNotRecording) datagrams_refused_.fetch_add(1, std::memory_order_relaxed);
  return r;
}

RecorderCounters Recorder::counters() const {
  const auto ld = [](const std::atomic<std::uint64_t>& a) {
    return a.load(std::memory_order_relaxed);
  };
  RecorderCounters c;
  c.frames_written = ld(frames_written_);
  c.frames_skipped = ld(frames_skipped_);
  c.frames_dropped = ld(frames_dropped_);
  c.frames_refused = ld(frames_refused_);
  c.datagrams_written = ld(datagrams_written_);
  c.datagrams_dropped = ld(datagrams_dropped_);
  c.datagrams_refused = ld(datagrams_refused_);
  c.bytes_written = ld(bytes_written_);
  return c;
}

void Recorder::run() {
  std::deque<FrameItem> frames;
  std::deque<DatagramItem> datagrams;
  for (;;) {
    bool stopping = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_requested_ || !frames_.empty() || !datagrams_.empty(); });
      frames.swap(frames_);
      datagrams.swap(datagrams_);
      stopping = stop_requested_;
    }
    space_.notify_all();
    // Datagrams first: they are small, and a frame arriving with them was captured later.
    std::uint64_t unwritten_frames = 0, unwritten_datagrams = 0;
    for (const DatagramItem& d : datagrams) {
      if (state() != RecorderState::kRecording || !write_datagram(d)) ++unwritten_datagrams;
    }
    for (const FrameItem& f : frames) {
      if (state() != RecorderState::kRecording || !write_frame(f)) ++unwritten_frames;
    }
    frames.clear();
    datagrams.clear();
    if (state() == RecorderState::kRecording) {
      datagram_log_.flush();
      frames_csv_.flush();
      if (!datagram_log_ || !frames_csv_) fail("cannot write frames.csv / datagrams.jsonl");
    }
    // Items queued when the recording ended (full or failed) were not written.
    frames_refused_.fetch_add(unwritten_frames, std::memory_order_relaxed);
    datagrams_refused_.fetch_add(unwritten_datagrams, std::memory_order_relaxed);
    if (state() != RecorderState::kRecording) {
      accepting_.store(false, std::memory_order_release);
      space_.notify_all();
    }
    if (stopping) return;
  }
}

bool Recorder::fits(std::uint64_t bytes) {
  if (bytes_written_.load(std::memory_order_relaxed) + bytes <= max_bytes_) return true;
  spdlog::warn("recording {}: size bound {} MB reached after {} frames; recording stopped",
               folder_, cfg_.max_size_mb, frames_written_.load());
  accepting_.store(false, std::memory_order_release);
  close_files();
  state_.store(RecorderState::kFull, std::memory_order_release);
  return false;
}

void Recorder::fail(const std::string& what) {
  spdlog::error("recording {}: {}; recording stopped", folder_, what);
  accepting_.store(false, std::memory_order_release);
  close_files();
  state_.store(RecorderState::kFailed, std::memory_order_release);
}

void Recorder::close_files() {
  if (frames_csv_.is_open()) frames_csv_.close();
  if (datagram_log_.is_open()) datagram_log_.close();
}

bool Recorder::write_datagram(const DatagramItem& d) {
  const std::string line =
      format_datagram_line(d.recv_ns, d.src_address, d.src_port, d.robot_id, d.bytes) + "\n";
  if (!fits(line.size())) return false;
  datagram_log_ << line;
  bytes_written_.fetch_add(line.size(), std::memory_order_relaxed);
  datagrams_written_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

bool Recorder::write_frame(const FrameItem& item) {
  if (item.frame.bgr.empty()) return false;
  png_.clear();
  try {
    if (!cv::imencode(".png", item.frame.bgr, png_, {cv::IMWRITE_PNG_COMPRESSION, cfg_.png_compression})) {
      fail("cannot encode frame " + std::to_string(item.frame.seq) + " as PNG");
      return false;
    }
  } catch (const cv::Exception& e) {
    fail(std::string("cannot encode frame as PNG: ") + e.what());
    return false;
  }
  char row[512];
  const FramePose& p = item.pose;
  const int n = std::snprintf(row, sizeof row,
                              "%d,%" PRId64 ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%" PRIu64 "\n",
                              next_frame_, static_cast<std::int64_t>(item.frame.stamp_ns),
                              p.observer_x_m, p.observer_y_m, p.observer_heading_rad,
                              p.cam_height_m, p.cam_pitch_rad, p.cam_roll_rad,
                              static_cast<std::uint64_t>(item.frame.seq));
  if (!fits(png_.size() + static_cast<std::uint64_t>(n))) return false;
  char name[32];
  std::snprintf(name, sizeof name, "/frames/%06d.png", next_frame_);
  const std::string path = folder_ + name;
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png_.data()), static_cast<std::streamsize>(png_.size()));
    if (!out) {
      fail("cannot write " + path);
      return false;
    }
  }
  frames_csv_ << row;
  if (image_width_ == 0) {
    image_width_ = item.frame.bgr.cols;
    image_height_ = item.frame.bgr.rows;
  }
  ++next_frame_;
  bytes_written_.fetch_add(png_.size() + static_cast<std::uint64_t>(n), std::memory_order_relaxed);
  frames_written_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void Recorder::write_meta(bool final_counts) {
  const std::string path = folder_ + "/meta.yaml";
  std::ofstream meta(path);
  if (!meta) {
    if (!final_counts) throw std::runtime_error(path + ": cannot write");
    spdlog::error("recording {}: cannot rewrite meta.yaml", folder_);
    return;
  }
  meta << "kind: recording\n";
  meta << "source: " << yaml_quoted(info_.source) << "\n";
  meta << "config: " << yaml_quoted(info_.config_file) << "\n";
  meta << "calibration_file: " << yaml_quoted(info_.calibration_file) << "\n";
  meta << "start_time_utc: " << start_time_utc_ << "\n";
  meta << "robot_ids: [";
  for (std::size_t i = 0; i < info_.robot_ids.size(); ++i) {
    meta << (i ? ", " : "") << info_.robot_ids[i];
  }
  meta << "]\n";
  meta << "every_nth_frame: " << cfg_.every_nth_frame << "\n";
  meta << "max_size_mb: " << cfg_.max_size_mb << "\n";
  if (final_counts) {
    const RecorderCounters c = counters();
    meta << "state: " << to_string(state()) << "\n";
    meta << "frames: " << c.frames_written << "\n";
    meta << "image_width: " << image_width_ << "\n";
    meta << "image_height: " << image_height_ << "\n";
    meta << "frames_dropped: " << c.frames_dropped << "\n";
    meta << "datagrams: " << c.datagrams_written << "\n";
    meta << "datagrams_dropped: " << c.datagrams_dropped << "\n";
    meta << "bytes: " << c.bytes_written << "\n";
  }
}

}  // namespace twinsight::record
