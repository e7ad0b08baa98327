// Fault injection for the camera path (docs/reliability.md): a FrameSource wrapper that makes the wrapped
// source vanish mid-stream and come back, as an unplugged and re-plugged camera does. After
// `vanish_after_frames` good frames, read() fails with kUnavailable ("vanished"); for
// `vanish_for_ms` from then on every open() fails with kUnavailable ("not present"); after
// that open() opens the wrapped source again and frames flow. With `repeat` the cycle starts
// over after each return. The capture thread's reopen-with-backoff does the recovering.
// Configured by the `source.fault` keys (source_config.hpp); off by default.
//
// Owned by the capture thread (thread-compatible), like the source it wraps; interrupt() is
// forwarded (thread-safe).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "twinsight/core/time.hpp"
#include "twinsight/io/frame_source.hpp"

namespace twinsight::io {

struct SourceFaultConfig {
  int vanish_after_frames = 0;  ///< Good frames before the source vanishes; 0 = no fault.
  int vanish_for_ms = 2000;     ///< How long it stays away (open() fails), ms.
  bool repeat = false;          ///< Vanish again after each return.
};

/// Counters; read on the owning thread.
struct SourceFaultCounters {
  std::uint64_t vanishes = 0;       ///< Times read() reported the source gone.
  std::uint64_t refused_opens = 0;  ///< open() calls failed while it was away.
  std::uint64_t returns = 0;        ///< Successful opens after a vanish.
};

class FaultySource final : public FrameSource {
 public:
  using Clock = std::function<TimeNs()>;
  /// `inner` must not be null. `clock` measures vanish_for_ms (default CLOCK_MONOTONIC).
  FaultySource(std::unique_ptr<FrameSource> inner, SourceFaultConfig cfg,
               Clock clock = monotonic_now);
  Status open() override;
  Status read(Frame& out) override;
  void close() override;
  void interrupt() override { inner_->interrupt(); }
  /// The wrapped source's name (logs and status read the same with the fault on).
  [[nodiscard]] std::string describe() const override { return inner_->describe(); }

  [[nodiscard]] const SourceFaultCounters& counters() const { return counters_; }

 private:
  enum class Phase : std::uint8_t { kPresent, kGone, kDone };
  std::unique_ptr<FrameSource> inner_;
  SourceFaultConfig cfg_;
  Clock clock_;
  Phase phase_;
  std::uint64_t frames_ = 0;  ///< Good frames since the last (re)open.
  TimeNs back_at_ns_ = 0;     ///< kGone: open() succeeds from here.
  bool inner_open_ = false;
  SourceFaultCounters counters_;
};

}  // namespace twinsight::io
