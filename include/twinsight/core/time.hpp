// Time stamps. All stamps in the pipeline are CLOCK_MONOTONIC nanoseconds.
// Thread-compatible (plain values and pure functions).
#pragma once
#include <cstdint>

namespace twinsight {

/// Nanoseconds on CLOCK_MONOTONIC (or a simulated clock with the same unit).
using TimeNs = std::int64_t;

constexpr double to_seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
constexpr TimeNs from_seconds(double s) { return static_cast<TimeNs>(s * 1e9); }

/// Current CLOCK_MONOTONIC time.
TimeNs monotonic_now();
/// Current CLOCK_REALTIME time (wall clock; may jump).
TimeNs realtime_now();

}  // namespace twinsight
