#include "twinsight/core/time.hpp"

#include <ctime>

namespace twinsight {
namespace {
TimeNs read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

TimeNs monotonic_now() { return read_clock(CLOCK_MONOTONIC); }
TimeNs realtime_now() { return read_clock(CLOCK_REALTIME); }

}  // namespace twinsight
