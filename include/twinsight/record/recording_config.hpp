// The `recording:` config section: twinsightd writes the frames it processes
// and every heading datagram it receives to a recording folder
// (docs/recording.md). Plain data and a pure parser; thread-compatible.
#pragma once
#include <string>

#include "twinsight/config/schema.hpp"

namespace twinsight::record {

struct RecordingConfig {
  bool enabled = false;
  /// Parent folder; each daemon start records into DIR/rec-YYYYMMDD-HHMMSS (UTC).
  std::string dir = "/var/lib/twinsight/recordings";
  /// Recording stops (state kFull) before the folder would exceed this size.
  double max_size_mb = 2048.0;
  int every_nth_frame = 1;             ///< Record every n-th processed frame (1 = all).
  int queue_capacity_frames = 8;       ///< Frames waiting for the writer; newer ones dropped.
  int queue_capacity_datagrams = 4096; ///< Datagrams waiting for the writer; newer ones dropped.
  int png_compression = 1;             ///< 0 (fast, large) .. 9 (slow, small); lossless.
};

/// Keys: enabled, dir, max_size_mb [1, 1e7], every_nth_frame [1, 10000],
/// queue_capacity_frames [1, 1024], queue_capacity_datagrams [1, 1e6],
/// png_compression [0, 9]. Calls m.finish().
RecordingConfig parse_recording_config(const config::Map& m);
/// The `recording:` section's keys.
const config::Section<RecordingConfig>& recording_config_schema();

}  // namespace twinsight::record
