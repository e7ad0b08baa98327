// `live_view:` config section: the annotated MJPEG view served over HTTP
// (docs/live_view.md). Plain data and a pure parser; thread-compatible.
// The whole section is [restart]: the server is set up once at start-up.
#pragma once
#include <string>

#include "twinsight/config/schema.hpp"

namespace twinsight::liveview {

struct LiveViewConfig {
  bool enabled = false;  ///< `enabled`: off by default.
  std::string bind_address =
      "127.0.0.1";          ///< `bind_address`: IPv4/IPv6 literal; localhost only by default.
  int port = 8765;          ///< `port`: TCP port, [0, 65535]; 0 = any free port.
  double max_fps = 10.0;    ///< `max_fps`: frames taken from the pipeline per s, (0, 60].
  int jpeg_quality = 75;    ///< `jpeg_quality`: cv::IMWRITE_JPEG_QUALITY, [1, 100].
  int max_width_px = 1280;  ///< `max_width_px`: wider frames are downscaled, [64, 8192].
  int max_clients = 4;      ///< `max_clients`: concurrent connections, [1, 64].
  double client_timeout_s = 10.0;  ///< `client_timeout_s`: a request or a write stuck this long
                                   ///< drops the client, [0.1, 3600].
  double frame_wait_s =
      5.0;  ///< `frame_wait_s`: /frame.jpg waits this long for a frame (then 503), [0.1, 600].
  int thread_nice = 10;      ///< `thread_nice`: added to the view thread's nice value, [0, 19].
  double map_range_m = 8.0;  ///< `map_range_m`: forward extent of the inset map, m, [1, 100].
  int map_size_px = 240;     ///< `map_size_px`: side of the inset map, px, [0, 2000]; 0 = none.
  /// `access_token`: the token every request must carry (`?token=` or `Authorization: Bearer`),
  /// 16-128 characters of A-Z a-z 0-9 . _ ~ -. Empty (the default): none on a loopback
  /// bind_address, one generated at start (and logged) on any other (liveview/access.hpp).
  std::string access_token;
};

/// Reads the `live_view:` mapping (range-checked, unknown keys rejected).
/// Throws config::ConfigError naming file, key path and value.
LiveViewConfig parse_live_view_config(const config::Map& m);
/// The `live_view:` section's keys.
const config::Section<LiveViewConfig>& live_view_config_schema();

}  // namespace twinsight::liveview
