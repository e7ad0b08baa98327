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

namespace {

/// uri -> kind and target; an unknown scheme or a gst pipeline without appsink fails.
void read_uri(const config::Map& m, SourceConfig& c) {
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
}

const config::Section<CameraControls>& controls_schema() {
  using C = CameraControls;
  static const auto s =
      config::Section<C>()
          .flag("exposure_auto", &C::exposure_auto, "true | false")
          .number("exposure_100us", &C::exposure_100us, -1, 1000000, "units of 100 us",
                  "manual exposure (-1 = leave as is)")
          .number("gain", &C::gain, -1, 100000, "driver units", "sensor gain (-1 = leave as is)")
          .flag("white_balance_auto", &C::white_balance_auto, "true | false")
          .number("white_balance_temperature_k", &C::white_balance_temperature_k, -1, 20000,
                  "kelvin", "white balance (-1 = leave as is)");
  return s;
}

const config::Section<SourceConfig::Sim>& sim_schema() {
  using S = SourceConfig::Sim;
  static const auto s =
      config::Section<S>()
          .text("heading_address", &S::heading_address,
                "where the simulated robots send their NimbRo heading datagrams (\"\" = none)")
          .number("heading_port", &S::heading_port, 1, 65535, "", "UDP port")
          .number("first_source_port", &S::first_source_port, 0, 65000, "",
                  "robot i (from 0) sends from this port + i (0 = ephemeral)")
          .flag("paced", &S::paced, "true: real time; false: as fast as rendered")
          .number("seed", &S::seed, -1, 1 << 30, "", "world seed (-1 = the scenario's seed)");
  return s;
}

const config::Section<SourceFaultConfig>& fault_schema() {
  using F = SourceFaultConfig;
  static const auto s =
      config::Section<F>()
          .number("vanish_after_frames", &F::vanish_after_frames, 0, 1'000'000'000, "frames",
                  "good frames before read() fails as if unplugged (0 = off)")
          .number("vanish_for_ms", &F::vanish_for_ms, 0, 600'000, "ms",
                  "then open() fails for this long; the capture thread reopens with backoff")
          .flag("repeat", &F::repeat,
                "true: vanish again every vanish_after_frames frames after each return");
  return s;
}

const config::Choices<PixelFormat> kPixelFormats = {{"yuyv", PixelFormat::kYuyv},
                                                    {"mjpeg", PixelFormat::kMjpeg}};
const config::Choices<EndAction> kEndActions = {{"reopen", EndAction::kReopen},
                                                {"stop", EndAction::kStop}};

}  // namespace

const config::Section<SourceConfig>& source_config_schema() {
  using S = SourceConfig;
  static const auto s =
      config::Section<S>()
          .note("Where frames come from:")
          .note("  v4l2:/dev/videoN   camera (mmap streaming)     file:PATH    video file (OpenCV/FFmpeg)")
          .note("  folder:PATH        images sorted by name        gst:PIPELINE GStreamer, must end in appsink")
          .note("  sim:SCENARIO       the synthetic world, rendered live (a name under config/scenarios/ or a path);")
          .note("                     its robots broadcast their headings to source.sim.heading_port")
          .custom("uri", read_uri, [](const S& c) { return config::format_value(c.uri); }, "",
                  "", "")
          .number("width_px", &S::width_px, 16, 8192, "pixels", "v4l2 frame width")
          .number("height_px", &S::height_px, 16, 8192, "pixels", "v4l2 frame height")
          .number("fps_hz", &S::fps_hz, 1, 1000, "frames per second", "v4l2 frame rate")
          .choice("pixel_format", &S::pixel_format, kPixelFormats, "v4l2 pixel format")
          .number("buffer_count", &S::buffer_count, 2, 32, "count", "v4l2 mmap buffers")
          .section("controls", &S::controls, controls_schema(),
                   "v4l2 camera controls; auto modes stay off for stable colours")
          .number("read_timeout_ms", &S::read_timeout_ms, 10, 60000, "ms",
                  "v4l2: no frame for this long counts as a failure")
          .number("playback_fps", &S::playback_fps, 0.0, 1000.0, "frames per second",
                  "file/folder pacing (0 = as fast as read)")
          .choice("on_end", &S::on_end, kEndActions,
                  "when a finite source ends: reopen (loop) or stop (the daemon exits 0)")
          .number("reopen_initial_ms", &S::reopen_initial_ms, 1, 60000, "ms",
                  "first reopen delay after a failure; doubles per failure")
          .number("reopen_max_ms", &S::reopen_max_ms, 1, 600000, "ms",
                  "reopen delay ceiling, >= reopen_initial_ms")
          .check([](const config::Map& m, S& c) {
            if (c.reopen_max_ms < c.reopen_initial_ms) {
              m.fail("reopen_max_ms", "an integer >= reopen_initial_ms (" +
                                          std::to_string(c.reopen_initial_ms) + ")");
            }
          })
          .section("sim", &S::sim, sim_schema(), "sim: only")
          .section("fault", &S::fault, fault_schema(),
                   "fault injection (tests, soak): the source vanishes and comes back");
  return s;
}

SourceConfig parse_source_config(const config::Map& m) { return source_config_schema().parse(m); }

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
