// Frame source configuration (the `source:` section) and the factory that
// turns it into a FrameSource. Plain data + pure functions; thread-compatible.
#pragma once
#include <memory>
#include <string>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/status.hpp"
#include "twinsight/io/fault_source.hpp"
#include "twinsight/io/frame_source.hpp"

namespace twinsight::io {

enum class SourceKind : std::uint8_t { kV4l2, kFile, kFolder, kGstreamer, kSim };
enum class PixelFormat : std::uint8_t { kYuyv, kMjpeg };
/// What the capture thread does when a finite source ends.
enum class EndAction : std::uint8_t {
  kReopen,  ///< Reopen it (a file or folder loops; a gst pipeline restarts).
  kStop,    ///< Stop capturing: state kEnded, the queue is closed.
};

/// V4L2 camera controls. A value of -1 leaves the driver's value as is; the
/// auto modes are switched off unless enabled here (colour segmentation needs
/// stable colours).
struct CameraControls {
  bool exposure_auto = false;
  int exposure_100us = -1;              ///< V4L2_CID_EXPOSURE_ABSOLUTE, units of 100 us.
  int gain = -1;                        ///< V4L2_CID_GAIN, driver units.
  bool white_balance_auto = false;
  int white_balance_temperature_k = -1; ///< V4L2_CID_WHITE_BALANCE_TEMPERATURE, kelvin.
};

struct SourceConfig {
  /// "v4l2:/dev/video0", "file:PATH", "folder:PATH", "gst:PIPELINE", "sim:SCENARIO".
  std::string uri = "sim:crossing";
  SourceKind kind = SourceKind::kSim;
  std::string target = "crossing";   ///< The uri after the scheme.
  // V4L2 only.
  int width_px = 1280;
  int height_px = 720;
  int fps_hz = 30;
  PixelFormat pixel_format = PixelFormat::kYuyv;
  int buffer_count = 4;                 ///< mmap buffers requested from the driver.
  CameraControls controls;
  // All sources.
  int read_timeout_ms = 2000;           ///< A read blocking longer is a failure (V4L2).
  double playback_fps = 0.0;            ///< file/folder pacing; 0 = as fast as read.
  EndAction on_end = EndAction::kReopen;
  int reopen_initial_ms = 100;          ///< First reopen delay; doubles per failure.
  int reopen_max_ms = 5000;             ///< Backoff ceiling.
  /// sim: only (section `source.sim`): where the simulated robots broadcast.
  struct Sim {
    std::string heading_address = "127.0.0.1";  ///< "" = no broadcasts.
    int heading_port = 17001;
    int first_source_port = 17101;  ///< Robot i (from 0) sends from this + i.
    bool paced = true;              ///< Real time (false: as fast as rendered).
    int seed = -1;                  ///< -1 = the scenario's seed.
  } sim;
  /// Section `source.fault`: make the source vanish and return on purpose (fault_source.hpp).
  SourceFaultConfig fault;
};

/// Parses the `source:` mapping (all keys optional, defaults above); ends with m.finish().
/// Throws config::ConfigError naming the key path on any bad value, including
/// an unknown uri scheme.
SourceConfig parse_source_config(const config::Map& m);
/// The `source:` section's keys.
const config::Section<SourceConfig>& source_config_schema();

/// Builds the source the config names (not opened yet), wrapped in a FaultySource when
/// source.fault.vanish_after_frames > 0.
struct MadeSource {
  std::unique_ptr<FrameSource> source;
  Status status;
};
MadeSource make_source(const SourceConfig& cfg);

}  // namespace twinsight::io
