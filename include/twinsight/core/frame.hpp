// A captured camera frame. Plain data; moved across the capture -> pipeline
// queue, owned by whoever holds it.
#pragma once
#include <cstdint>
#include <opencv2/core.hpp>

#include "twinsight/core/time.hpp"

namespace twinsight {

struct Frame {
  cv::Mat bgr;              ///< 8-bit, 3 channels, BGR.
  TimeNs stamp_ns = 0;      ///< Exposure time stamp, CLOCK_MONOTONIC (or sim clock).
  std::uint64_t seq = 0;    ///< Sequence number assigned by the source, from 0.
  TimeNs captured_ns = 0;   ///< CLOCK_MONOTONIC when the capture thread got it from the source.
};

}  // namespace twinsight
