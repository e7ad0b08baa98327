#include "twinsight/liveview/config.hpp"

#include <boost/asio/ip/address.hpp>

#include "twinsight/liveview/access.hpp"

namespace twinsight::liveview {

namespace {
void check_live_view(const config::Map& m, LiveViewConfig& c) {
  if (!c.access_token.empty() && !is_valid_token(c.access_token)) {
    m.fail("access_token", "16 to 128 characters of A-Z a-z 0-9 . _ ~ - (or empty)");
  }
  boost::system::error_code ec;
  (void)boost::asio::ip::make_address(c.bind_address, ec);
  if (ec) m.fail("bind_address", "an IPv4 or IPv6 address literal (127.0.0.1 = this machine only)");
}
}  // namespace

const config::Section<LiveViewConfig>& live_view_config_schema() {
  using L = LiveViewConfig;
  static const auto s =
      config::Section<L>()
          .flag("enabled", &L::enabled, "off by default; true serves http://bind_address:port/")
          .text("bind_address", &L::bind_address,
                "IPv4/IPv6 literal; 127.0.0.1 = this machine only (0.0.0.0: every interface)")
          .number("port", &L::port, 0, 65535, "", "TCP port (0 = any free port, logged)")
          .number("max_fps", &L::max_fps, 0.01, 60.0, "per s",
                  "frames taken from the pipeline at most")
          .number("jpeg_quality", &L::jpeg_quality, 1, 100, "", "JPEG quality")
          .number("max_width_px", &L::max_width_px, 64, 8192, "px",
                  "wider frames are downscaled before annotation")
          .number("max_clients", &L::max_clients, 1, 64, "",
                  "open connections at most (more get 503)")
          .number("client_timeout_s", &L::client_timeout_s, 0.1, 3600.0, "s",
                  "a request or a write stuck this long drops the client")
          .number("frame_wait_s", &L::frame_wait_s, 0.1, 600.0, "s",
                  "GET /frame.jpg waits this long for a frame (then 503)")
          .number("thread_nice", &L::thread_nice, 0, 19, "",
                  "added to the view thread's nice value (annotate + encode + serve)")
          .number("map_range_m", &L::map_range_m, 1.0, 100.0, "m",
                  "forward extent of the inset top-down map")
          .number("map_size_px", &L::map_size_px, 0, 2000, "px",
                  "side of the inset map (0 = no map)")
          .text("access_token", &L::access_token,
                "every request must carry it (?token= or Authorization: Bearer), 16-128 of "
                "A-Za-z0-9._~-; empty: none on a loopback bind_address, generated at start "
                "(logged) on any other")
          .check(check_live_view);
  return s;
}

LiveViewConfig parse_live_view_config(const config::Map& m) {
  return live_view_config_schema().parse(m);
}

}  // namespace twinsight::liveview
