#include "twinsight/liveview/config.hpp"

#include <boost/asio/ip/address.hpp>

#include "twinsight/liveview/access.hpp"

namespace twinsight::liveview {

LiveViewConfig parse_live_view_config(const config::Map& m) {
  LiveViewConfig c;
  m.read("enabled", c.enabled);
  m.read("bind_address", c.bind_address);
  m.read("port", c.port, 0, 65535);
  m.read("max_fps", c.max_fps, 0.01, 60.0);
  m.read("jpeg_quality", c.jpeg_quality, 1, 100);
  m.read("max_width_px", c.max_width_px, 64, 8192);
  m.read("max_clients", c.max_clients, 1, 64);
  m.read("client_timeout_s", c.client_timeout_s, 0.1, 3600.0);
  m.read("frame_wait_s", c.frame_wait_s, 0.1, 600.0);
  m.read("thread_nice", c.thread_nice, 0, 19);
  m.read("map_range_m", c.map_range_m, 1.0, 100.0);
  m.read("map_size_px", c.map_size_px, 0, 2000);
  m.read("access_token", c.access_token);
  if (!c.access_token.empty() && !is_valid_token(c.access_token)) {
    m.fail("access_token", "16 to 128 characters of A-Z a-z 0-9 . _ ~ - (or empty)");
  }
  boost::system::error_code ec;
  (void)boost::asio::ip::make_address(c.bind_address, ec);
  if (ec) m.fail("bind_address", "an IPv4 or IPv6 address literal (127.0.0.1 = this machine only)");
  m.finish();
  return c;
}

}  // namespace twinsight::liveview
