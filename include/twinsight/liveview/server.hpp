// The live view's HTTP server (Boost.Beast, docs/live_view.md):
//   GET /             a small HTML page: the stream, the status text, counters
//   GET /stream.mjpg  multipart/x-mixed-replace MJPEG, one part per rendered frame
//   GET /frame.jpg    the next rendered frame as one JPEG
//   GET /status.json  counters, the daemon's last status line and its figures ("daemon")
// Anything else: 404; methods other than GET: 405; malformed requests: 400;
// over max_clients connections: 503. When the server has an access token (always when bound
// beyond loopback, liveview/access.hpp) a GET without it, or with another, is 403 (counted as
// `forbidden`, logged at most once per 5 s with the client's address); the page passes the
// token of its own URL on to the stream and /status.json.
//
// Threads: the server owns one thread (the "view thread", niced to
// LiveViewConfig::thread_nice) running its own io_context: it accepts and
// serves clients, annotates (view::annotate) and JPEG-encodes frames. The
// pipeline thread only calls offer() per processed frame: when no client
// wants frames, or the last accepted frame is less than 1/max_fps old, that is
// an atomic load and a clock read; otherwise it copies the frame (into a
// reused buffer) and a slim copy of the results into a single-slot mailbox
// (newest wins) and wakes the view thread. Nothing the pipeline thread does
// waits for a client: a slow client skips frames (each client is sent the
// newest frame once its previous write completed), a client stuck for
// client_timeout_s is dropped.
//
// offer() is for one thread (the pipeline thread); set_status_line() and
// counters() are thread-safe; start()/stop() belong to the owning thread.
#pragma once
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "twinsight/core/status.hpp"
#include "twinsight/liveview/access.hpp"
#include "twinsight/liveview/config.hpp"
#include "twinsight/pipeline/frame_processor.hpp"

namespace twinsight::liveview {

enum class OfferResult : std::uint8_t {
  kNoClient,     ///< Nobody is watching: nothing copied.
  kRateLimited,  ///< Within 1/max_fps of the last accepted frame: nothing copied.
  kAccepted,     ///< Copied into the mailbox.
  kReplaced,     ///< Copied; replaced a frame the view thread had not rendered yet.
  kNotRunning,   ///< The server is not started (or stopped).
};

/// Monotonic counters since start() (and current client counts), thread-safe snapshot.
struct LiveViewCounters {
  std::uint64_t clients_now = 0;        ///< Open connections.
  std::uint64_t streams_now = 0;        ///< Of which streaming /stream.mjpg.
  std::uint64_t connections = 0;        ///< Accepted connections.
  std::uint64_t rejected_busy = 0;      ///< Refused with 503 (max_clients).
  std::uint64_t requests = 0;           ///< Parsed requests.
  std::uint64_t bad_requests = 0;       ///< 400 (malformed) and 405 (method).
  std::uint64_t not_found = 0;          ///< 404.
  std::uint64_t client_timeouts = 0;    ///< Requests or writes that timed out (client dropped).
  std::uint64_t offered = 0;            ///< offer() calls (frames the pipeline processed).
  std::uint64_t skipped_no_client = 0;  ///< offer() with nobody watching.
  std::uint64_t skipped_rate = 0;       ///< offer() within 1/max_fps.
  std::uint64_t accepted = 0;           ///< Frames copied into the mailbox.
  std::uint64_t replaced = 0;           ///< Accepted frames replaced before they were rendered.
  std::uint64_t rendered = 0;           ///< Frames annotated and encoded.
  std::uint64_t encode_failures = 0;    ///< cv::imencode failures.
  std::uint64_t parts_sent = 0;         ///< JPEGs written to clients (stream parts + frame.jpg).
  std::uint64_t parts_skipped = 0;      ///< Newer frames a busy (slow) client did not get.
  std::uint64_t frame_timeouts = 0;     ///< /frame.jpg answered 503 after frame_wait_s.
  std::uint64_t forbidden = 0;          ///< 403: no access token or a wrong one.
  double render_ms_last = 0.0;          ///< Annotate + encode time of the last frame, ms.
};

class LiveViewServer {
 public:
  /// `observer_heading_rad`: camera.observer_heading_rad (the map's frame).
  LiveViewServer(LiveViewConfig config, double observer_heading_rad);
  ~LiveViewServer();  ///< stop().
  LiveViewServer(const LiveViewServer&) = delete;
  LiveViewServer& operator=(const LiveViewServer&) = delete;

  /// Binds bind_address:port and starts the view thread. The error names the
  /// address and port (e.g. already in use).
  Status start();
  /// Closes every connection and joins the view thread. Idempotent.
  void stop();
  /// The bound TCP port (after start(); useful with port 0).
  [[nodiscard]] int port() const;
  /// "http://127.0.0.1:8765/" (after start()); without the token.
  [[nodiscard]] std::string url() const;
  /// The token requests must carry (empty: none) and where it came from; fixed at construction.
  [[nodiscard]] const AccessToken& access() const;

  /// Pipeline thread, after each frame: `bgr` is the frame, `out` its results.
  /// Never blocks on clients; copies only when a client waits and max_fps allows.
  OfferResult offer(const cv::Mat& bgr, const pipeline::FrameOutput& out, std::uint64_t seq);

  /// The daemon's status line, drawn on the frames and served in /status.json; `daemon_json`
  /// (one JSON value, parsed here and served, keys in their order, as the "daemon" member;
  /// empty = none; text that does not parse is logged and left out) carries the same figures
  /// for programs.
  void set_status_line(std::string line, const std::string& daemon_json = {});

  [[nodiscard]] LiveViewCounters counters() const;
  /// One line for the daemon's log: "live_view: clients=1 streams=1 served=..".
  [[nodiscard]] std::string summary() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The page served at GET / (exposed for tests).
const std::string& index_html();

}  // namespace twinsight::liveview
