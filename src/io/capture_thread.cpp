#include "twinsight/io/capture_thread.hpp"

#include <algorithm>
#include <chrono>

#include <spdlog/spdlog.h>

namespace twinsight::io {
namespace {
/// Consecutive kIoError reads (bad frames, time-outs) before the source is reopened.
constexpr int kMaxConsecutiveIoErrors = 5;
}  // namespace

const char* to_string(CaptureState s) {
  switch (s) {
    case CaptureState::kIdle: return "idle";
    case CaptureState::kOpening: return "opening";
    case CaptureState::kStreaming: return "streaming";
    case CaptureState::kReopening: return "reopening";
    case CaptureState::kEnded: return "ended";
  }
  return "?";
}

CaptureOptions capture_options(const SourceConfig& cfg) {
  return {cfg.on_end, cfg.reopen_initial_ms, cfg.reopen_max_ms};
}

CaptureThread::CaptureThread(std::unique_ptr<FrameSource> source, SpscQueue<Frame>& queue,
                             CaptureOptions options)
    : source_(std::move(source)),
      queue_(queue),
      options_(options),
      name_(source_ ? source_->describe() : std::string("<none>")) {}

CaptureThread::~CaptureThread() { stop(); }

Status CaptureThread::open_now() {
  state_.store(CaptureState::kOpening);
  Status s = source_->open();
  opened_ = s.is_ok();
  if (!opened_) {
    open_failures_.fetch_add(1);
    set_error(s.message);
  }
  return s;
}

void CaptureThread::start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void CaptureThread::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_.store(true);
  }
  cv_.notify_all();
  if (source_) source_->interrupt();
  if (thread_.joinable()) thread_.join();
  if (!queue_.closed()) queue_.close();
}

std::string CaptureThread::last_error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return last_error_;
}

void CaptureThread::set_error(std::string msg) {
  std::lock_guard<std::mutex> lock(mu_);
  last_error_ = std::move(msg);
}

bool CaptureThread::sleep_ms(int ms) {
  std::unique_lock<std::mutex> lock(mu_);
  return !cv_.wait_for(lock, std::chrono::milliseconds(ms), [this] { return stop_.load(); });
}

void CaptureThread::run() {
  int backoff_ms = options_.reopen_initial_ms;
  int io_errors = 0;
  if (!opened_) {
    state_.store(CaptureState::kOpening);
    Status s = source_->open();
    if (!s.is_ok()) {
      open_failures_.fetch_add(1);
      set_error(s.message);
      spdlog::warn("capture: {}", s.message);
      state_.store(CaptureState::kReopening);
    }
    opened_ = s.is_ok();
  }
  if (opened_) state_.store(CaptureState::kStreaming);

  Frame frame;
  while (!stop_.load()) {
    if (!opened_) {
      // Reopen with exponential backoff.
      state_.store(CaptureState::kReopening);
      if (!sleep_ms(backoff_ms)) break;
      Status s = source_->open();
      if (!s.is_ok()) {
        open_failures_.fetch_add(1);
        set_error(s.message);
        spdlog::warn("capture: reopen failed ({}), next try in {} ms", s.message,
                     std::min(backoff_ms * 2, options_.reopen_max_ms));
        backoff_ms = std::min(backoff_ms * 2, options_.reopen_max_ms);
        continue;
      }
      opened_ = true;
      seq_gap_counter_.reset();  // a reopened source numbers its frames afresh
      reopens_.fetch_add(1);
      backoff_ms = options_.reopen_initial_ms;
      io_errors = 0;
      spdlog::info("capture: {} reopened", name_);
      state_.store(CaptureState::kStreaming);
    }
    Status s = source_->read(frame);
    if (stop_.load()) break;
    if (s.is_ok()) {
      io_errors = 0;
      frame.captured_ns = monotonic_now();
      const SeqObservation seq = seq_gap_counter_.observe(frame.seq);
      if (seq.gaps > 0) seq_gaps_.fetch_add(seq.gaps);
      if (seq.step == SeqStep::kRestart) seq_restarts_.fetch_add(1);
      if (frame.stamp_ns == 0) frame.stamp_ns = frame.captured_ns;
      queue_.push(std::move(frame));
      frame = Frame{};
      frames_.fetch_add(1);
      continue;
    }
    if (s.code == StatusCode::kEndOfStream) {
      ends_.fetch_add(1);
      source_->close();
      opened_ = false;
      if (options_.on_end == EndAction::kStop) {
        spdlog::info("capture: {} ended", name_);
        break;
      }
      spdlog::info("capture: {} ended, reopening", name_);
      backoff_ms = options_.reopen_initial_ms;
      continue;
    }
    read_failures_.fetch_add(1);
    set_error(s.message);
    if (s.code == StatusCode::kIoError && ++io_errors < kMaxConsecutiveIoErrors) {
      spdlog::debug("capture: {}", s.message);
      continue;
    }
    spdlog::warn("capture: {}; reopening in {} ms", s.message, backoff_ms);
    source_->close();
    opened_ = false;
  }
  if (opened_) source_->close();
  opened_ = false;
  state_.store(CaptureState::kEnded);
  queue_.close();
}

}  // namespace twinsight::io
