#include "twinsight/record/recording_config.hpp"

namespace twinsight::record {

RecordingConfig parse_recording_config(const config::Map& m) {
  RecordingConfig c;
  m.read("enabled", c.enabled);
  m.read("dir", c.dir);
  if (c.dir.empty()) m.fail("dir", "a folder path");
  m.read("max_size_mb", c.max_size_mb, 1.0, 1e7);
  m.read("every_nth_frame", c.every_nth_frame, 1, 10000);
  m.read("queue_capacity_frames", c.queue_capacity_frames, 1, 1024);
  m.read("queue_capacity_datagrams", c.queue_capacity_datagrams, 1, 1000000);
  m.read("png_compression", c.png_compression, 0, 9);
  m.finish();
  return c;
}

}  // namespace twinsight::record
