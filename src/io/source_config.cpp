#include "twinsight/io/source_config.hpp"

#include <string_view>

#include "twinsight/io/sim_source.hpp"
#include "twinsight/io/sources.hpp"

namespace twinsight::io {
namespace {

struct Scheme {
  std::string_view prefix;
  SourceKind kind;
};
constexpr Scheme kSchemes[] = {
    {"v4l2:", SourceKind::kV4l2},       {"file:", SourceKind::kFile},
    {"folder:", SourceKind::kFolder},   {"gst:", SourceKind::kGstreamer},
    {"sim:", SourceKind::kSim},
};

}  // namespace

SourceConfig parse_source_config(const config::Map& m) {
  SourceConfig c;
  m.read("uri", c.uri);
  bool known = false;
  for (const Scheme& s : kSchemes) {
    if (std::string_view(c.uri).starts_with(s.prefix)) {
      c.kind = s.kind;
      c.target = c.uri.substr(s.prefix.size());
      known = true;
      break;
    }
  }
  if (!known || c.target.empty()) {
    m.fail("uri", "'v4l2:DEVICE', 'file:PATH', 'folder:PATH', 'gst:PIPELINE' or 'sim:SCENARIO'");
  }
  if (c.kind == SourceKind::kGstreamer && c.target.find("appsink") == std::string::npos) {
    m.fail("uri", "a GStreamer pipeline ending in appsink");
  }
  m.read("width_px", c.width_px, 16, 8192);
  m.read("height_px", c.height_px, 16, 8192);
  m.read("fps_hz", c.fps_hz, 1, 1000);
  std::string fmt = "yuyv";
  m.read_choice("pixel_format", fmt, {"yuyv", "mjpeg"});
  c.pixel_format = fmt == "mjpeg" ? PixelFormat::kMjpeg : PixelFormat::kYuyv;
  m.read("buffer_count", c.buffer_count, 2, 32);
  {
    const config::Map ctl = m.map("controls");
    ctl.read("exposure_auto", c.controls.exposure_auto);
    ctl.read("exposure_100us", c.controls.exposure_100us, -1, 1000000);
    ctl.read("gain", c.controls.gain, -1, 100000);
    ctl.read("white_balance_auto", c.controls.white_balance_auto);
    ctl.read("white_balance_temperature_k", c.controls.white_balance_temperature_k, -1, 20000);
    ctl.finish();
  }
  {
    const config::Map sim = m.map("sim");
    sim.read("heading_address", c.sim.heading_address);
    sim.read("heading_port", c.sim.heading_port, 1, 65535);
    sim.read("first_source_port", c.sim.first_source_port, 0, 65000);
    sim.read("paced", c.sim.paced);
    sim.read("seed", c.sim.seed, -1, 1 << 30);
    sim.finish();
  }
  {
    const config::Map fault = m.map("fault");
    fault.read("vanish_after_frames", c.fault.vanish_after_frames, 0, 1'000'000'000);
    fault.read("vanish_for_ms", c.fault.vanish_for_ms, 0, 600'000);
    fault.read("repeat", c.fault.repeat);
    fault.finish();
  }
  m.read("read_timeout_ms", c.read_timeout_ms, 10, 60000);
  m.read("playback_fps", c.playback_fps, 0.0, 1000.0);
  std::string end = "reopen";
  m.read_choice("on_end", end, {"reopen", "stop"});
  c.on_end = end == "stop" ? EndAction::kStop : EndAction::kReopen;
  m.read("reopen_initial_ms", c.reopen_initial_ms, 1, 60000);
  m.read("reopen_max_ms", c.reopen_max_ms, 1, 600000);
  if (c.reopen_max_ms < c.reopen_initial_ms) {
    m.fail("reopen_max_ms", "an integer >= reopen_initial_ms (" +
                                std::to_string(c.reopen_initial_ms) + ")");
  }
  m.finish();
  return c;
}

namespace {
MadeSource make_plain_source(const SourceConfig& cfg) {
  switch (cfg.kind) {
    case SourceKind::kV4l2:
      return {std::make_unique<V4l2Source>(cfg), Status::ok()};
    case SourceKind::kFile:
      return {std::make_unique<VideoFileSource>(cfg.target, cfg.playback_fps), Status::ok()};
    case SourceKind::kFolder:
      return {std::make_unique<ImageFolderSource>(cfg.target, cfg.playback_fps), Status::ok()};
    case SourceKind::kGstreamer:
      return {std::make_unique<GstreamerSource>(cfg.target), Status::ok()};
    case SourceKind::kSim:
      return {std::make_unique<SimSource>(cfg), Status::ok()};
  }
  return {nullptr, Status::error(StatusCode::kInvalidInput, cfg.uri + ": unknown source kind")};
}
}  // namespace

MadeSource make_source(const SourceConfig& cfg) {
  MadeSource made = make_plain_source(cfg);
  if (made.source && cfg.fault.vanish_after_frames > 0) {
    made.source = std::make_unique<FaultySource>(std::move(made.source), cfg.fault);
  }
  return made;
}

}  // namespace twinsight::io
