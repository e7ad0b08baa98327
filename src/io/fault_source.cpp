#include "twinsight/io/fault_source.hpp"

#include <stdexcept>

namespace twinsight::io {

FaultySource::FaultySource(std::unique_ptr<FrameSource> inner, SourceFaultConfig cfg,
                           Clock clock)
    : inner_(std::move(inner)),
      cfg_(cfg),
      clock_(std::move(clock)),
      phase_(cfg.vanish_after_frames > 0 ? Phase::kPresent : Phase::kDone) {
  if (!inner_) throw std::invalid_argument("FaultySource: null source");
}

Status FaultySource::open() {
  if (phase_ == Phase::kGone) {
    if (clock_() < back_at_ns_) {
      ++counters_.refused_opens;
      return Status::error(StatusCode::kUnavailable,
                           describe() + ": not present (injected fault: source.fault)");
    }
    phase_ = cfg_.repeat ? Phase::kPresent : Phase::kDone;
    ++counters_.returns;
  }
  Status s = inner_->open();
  inner_open_ = s.is_ok();
  frames_ = 0;
  return s;
}

Status FaultySource::read(Frame& out) {
  if (phase_ == Phase::kGone) {
    return Status::error(StatusCode::kUnavailable, describe() + ": vanished (injected fault)");
  }
  if (phase_ == Phase::kPresent &&
      frames_ >= static_cast<std::uint64_t>(cfg_.vanish_after_frames)) {
    // Unplugged: the device is gone, so is whatever the driver held.
    inner_->close();
    inner_open_ = false;
    phase_ = Phase::kGone;
    back_at_ns_ = clock_() + static_cast<TimeNs>(cfg_.vanish_for_ms) * 1'000'000;
    ++counters_.vanishes;
    return Status::error(StatusCode::kUnavailable,
                         describe() + ": vanished after " + std::to_string(frames_) +
                             " frames (injected fault: source.fault)");
  }
  Status s = inner_->read(out);
  if (s.is_ok()) ++frames_;
  return s;
}

void FaultySource::close() {
  if (inner_open_) inner_->close();
  inner_open_ = false;
}

}  // namespace twinsight::io
