#include "twinsight/record/recording_config.hpp"

namespace twinsight::record {

const config::Section<RecordingConfig>& recording_config_schema() {
  using R = RecordingConfig;
  static const auto s =
      config::Section<R>()
          .flag("enabled", &R::enabled,
                "true: each start records into dir/rec-YYYYMMDD-HHMMSS (UTC)")
          .text("dir", &R::dir, "parent folder (created)")
          .check([](const config::Map& m, R& c) {
            if (c.dir.empty()) m.fail("dir", "a folder path");
          })
          .number("max_size_mb", &R::max_size_mb, 1.0, 1e7, "MiB",
                  "stop recording (state full) before the folder exceeds this")
          .number("every_nth_frame", &R::every_nth_frame, 1, 10000, "",
                  "record every n-th processed frame")
          .number("queue_capacity_frames", &R::queue_capacity_frames, 1, 1024, "frames",
                  "waiting for the writer thread; newer ones dropped")
          .number("queue_capacity_datagrams", &R::queue_capacity_datagrams, 1, 1000000,
                  "datagrams", "waiting for the writer; newer ones dropped")
          .number("png_compression", &R::png_compression, 0, 9, "",
                  "PNG level, 0 (fast) .. 9 (small); always lossless");
  return s;
}

RecordingConfig parse_recording_config(const config::Map& m) {
  return recording_config_schema().parse(m);
}

}  // namespace twinsight::record
