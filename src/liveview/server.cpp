#include "twinsight/liveview/server.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <list>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "twinsight/core/decimal.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/liveview/access.hpp"
#include "twinsight/liveview/latest_slot.hpp"
#include "twinsight/view/annotate.hpp"
#include "twinsight/view/scene.hpp"

namespace twinsight::liveview {
namespace {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

constexpr const char* kBoundary = "twinsightframe";

/// One encoded frame, shared read-only by every client it is sent to.
struct Jpeg {
  std::uint64_t seq = 0;
  int width_px = 0, height_px = 0;
  std::vector<uchar> bytes;
};

/// What the pipeline thread hands over: the frame and a slim copy of its results.
struct Item {
  cv::Mat bgr;
  view::Scene scene;
};

struct AtomicCounters {
  std::atomic<std::uint64_t> clients_now{0}, streams_now{0}, connections{0}, rejected_busy{0},
      requests{0}, bad_requests{0}, not_found{0}, client_timeouts{0}, offered{0},
      skipped_no_client{0}, skipped_rate{0}, accepted{0}, replaced{0}, rendered{0},
      encode_failures{0}, parts_sent{0}, parts_skipped{0}, frame_timeouts{0}, forbidden{0};
  std::atomic<double> render_ms_last{0.0};
};

void bump(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

class Session;

struct LiveViewServer::Impl {
  Impl(LiveViewConfig c, double obs)
      : cfg(std::move(c)),
        observer_heading_rad(obs),
        access(resolve_access_token(cfg.access_token, bind_scope(cfg.bind_address))) {}

  void render();
  void accept();
  void remove(Session* s);
  std::string status_json() const;
  std::string status_line_copy() const {
    std::lock_guard<std::mutex> lock(status_mutex);
    return status_line;
  }
  nlohmann::ordered_json daemon_copy() const {
    std::lock_guard<std::mutex> lock(status_mutex);
    return daemon;
  }

  /// A refused request: counted; logged at most once per 5 s (view thread).
  void refuse(const std::string& peer, const std::string& target, AccessVerdict v);

  LiveViewConfig cfg;
  double observer_heading_rad;
  AccessToken access;              ///< Fixed at construction.
  TimeNs last_refusal_log_ns = 0;  ///< View thread only.
  asio::io_context io;
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work;
  tcp::acceptor acceptor{io};
  std::thread thread;
  std::atomic<bool> running{false};
  int bound_port = 0;

  // Pipeline thread.
  TimeNs last_accept_ns = 0;
  TimeNs min_period_ns = 0;
  LatestSlot<Item> slot;
  std::atomic<bool> wake_pending{false};
  std::atomic<int> wanted{0};  ///< Streams + /frame.jpg waiters.

  // View thread only.
  Item front;
  std::shared_ptr<const Jpeg> latest;
  std::list<std::shared_ptr<Session>> sessions;
  std::vector<std::weak_ptr<Session>> waiters;

  mutable std::mutex status_mutex;
  std::string status_line;
  nlohmann::ordered_json daemon;  ///< The daemon's figures; null: none.
  AtomicCounters c;
};

namespace {
using Impl = LiveViewServer::Impl;
}

/// One client connection; view thread only.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, Impl& impl, bool busy)
      : stream_(std::move(socket)), impl_(impl), timer_(impl.io), busy_(busy) {}

  void start() { read_request(); }

  /// A new rendered frame: streams get it (or skip it while busy), waiters are answered.
  void deliver(const std::shared_ptr<const Jpeg>& j) {
    if (mode_ != Mode::kStream) return;
    if (pending_) bump(impl_.c.parts_skipped);
    pending_ = j;
    if (!writing_) write_part();
  }
  void answer_frame(const std::shared_ptr<const Jpeg>& j) {
    if (mode_ != Mode::kWaitFrame) return;
    leave_wait();
    auto res =
        std::make_shared<http::response<http::vector_body<uchar>>>(http::status::ok, version_);
    res->set(http::field::content_type, "image/jpeg");
    res->set(http::field::cache_control, "no-store");
    res->set("X-Frame-Seq", std::to_string(j->seq));
    res->body() = j->bytes;
    bump(impl_.c.parts_sent);
    send(std::move(res));
  }

  /// Idempotent.
  void close() {
    if (mode_ == Mode::kClosed) return;
    if (mode_ == Mode::kStream) {
      impl_.c.streams_now.fetch_sub(1);
      impl_.wanted.fetch_sub(1);
    }
    if (mode_ == Mode::kWaitFrame) leave_wait();
    mode_ = Mode::kClosed;
    timer_.cancel();
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
    impl_.c.clients_now.fetch_sub(1);
    impl_.remove(this);
  }

 private:
  enum class Mode : std::uint8_t { kRequest, kWaitFrame, kStream, kClosed };

  std::chrono::steady_clock::duration timeout() const {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(impl_.cfg.client_timeout_s));
  }

  void leave_wait() {
    if (mode_ != Mode::kWaitFrame) return;
    mode_ = Mode::kRequest;
    impl_.wanted.fetch_sub(1);
    timer_.cancel();
  }

  void read_request() {
    parser_.emplace();
    parser_->header_limit(8 * 1024);
    parser_->body_limit(4 * 1024);
    stream_.expires_after(timeout());
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (mode_ == Mode::kClosed) return;
    stream_.expires_never();
    if (ec == http::error::end_of_stream || ec == asio::error::eof ||
        ec == asio::error::connection_reset || ec == asio::error::operation_aborted) {
      return close();
    }
    if (ec == beast::error::timeout) {
      bump(impl_.c.client_timeouts);
      return close();
    }
    if (ec) {
      bump(impl_.c.bad_requests);
      keep_alive_ = false;
      return send_text(http::status::bad_request, "text/plain",
                       "bad request: " + ec.message() + "\n");
    }
    handle(parser_->get());
  }

  void handle(const http::request<http::string_body>& req) {
    bump(impl_.c.requests);
    version_ = req.version();
    keep_alive_ = req.keep_alive();
    if (busy_) {
      bump(impl_.c.rejected_busy);
      keep_alive_ = false;
      return send_text(http::status::service_unavailable, "text/plain",
                       "live view busy: max_clients (" + std::to_string(impl_.cfg.max_clients) +
                           ") connections open\n");
    }
    if (req.method() != http::verb::get) {
      bump(impl_.c.bad_requests);
      keep_alive_ = false;
      return send_text(http::status::method_not_allowed, "text/plain", "only GET is served\n",
                       true);
    }
    std::string target(req.target());
    if (const AccessVerdict v = check_access(
            impl_.access.token, presented_token(target, authorization(req)));
        v != AccessVerdict::kAllowed) {
      impl_.refuse(peer(), target.substr(0, target.find('?')), v);
      keep_alive_ = false;
      return send_text(http::status::forbidden, "text/plain",
                       std::string("forbidden: ") + to_string(v) +
                           "; this live view needs its access token: open the URL the daemon "
                           "logged at start (?token=...) or send Authorization: Bearer <token> "
                           "(live_view.access_token)\n");
    }
    if (const auto q = target.find('?'); q != std::string::npos) target.resize(q);
    if (target == "/" || target == "/index.html") {
      return send_text(http::status::ok, "text/html; charset=utf-8", index_html());
    }
    if (target == "/status.json") {
      return send_text(http::status::ok, "application/json", impl_.status_json());
    }
    if (target == "/frame.jpg") return wait_frame();
    if (target == "/stream.mjpg") return start_stream();
    bump(impl_.c.not_found);
    return send_text(http::status::not_found, "text/plain", "not found: " + target + "\n");
  }

  /// The request's Authorization header value (empty when absent).
  static std::string_view authorization(const http::request<http::string_body>& req) {
    const auto v = req[http::field::authorization];
    return {v.data(), v.size()};
  }

  /// "address:port" of the client ("?" once the socket is gone).
  std::string peer() {
    beast::error_code ec;
    const tcp::endpoint ep = stream_.socket().remote_endpoint(ec);
    if (ec) return "?";
    return ep.address().to_string() + ":" + std::to_string(ep.port());
  }

  void wait_frame() {
    mode_ = Mode::kWaitFrame;
    impl_.wanted.fetch_add(1);
    impl_.waiters.push_back(weak_from_this());
    timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(impl_.cfg.frame_wait_s)));
    const std::uint64_t gen = ++write_gen_;
    timer_.async_wait([self = shared_from_this(), gen](const boost::system::error_code& ec) {
      if (ec || gen != self->write_gen_ || self->mode_ != Mode::kWaitFrame) return;
      self->leave_wait();
      bump(self->impl_.c.frame_timeouts);
      char buf[96];
      std::snprintf(buf, sizeof buf, "no frame from the pipeline within %.1f s\n",
                    self->impl_.cfg.frame_wait_s);
      self->send_text(http::status::service_unavailable, "text/plain", buf);
    });
  }

  void start_stream() {
    mode_ = Mode::kStream;
    impl_.c.streams_now.fetch_add(1);
    impl_.wanted.fetch_add(1);
    head_ = std::string("HTTP/1.1 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=") +
            kBoundary +
            "\r\nCache-Control: no-store\r\nPragma: no-cache\r\nConnection: close\r\n\r\n";
    arm_write_timer();
    asio::async_write(stream_.socket(), asio::buffer(head_),
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        self->on_part_written(ec, false);
                      });
    watch_for_close();
  }

  /// While streaming the client sends nothing; a read completing means it closed.
  void watch_for_close() {
    stream_.socket().async_read_some(
        asio::buffer(drain_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
          if (self->mode_ == Mode::kClosed) return;
          if (ec) return self->close();
          self->watch_for_close();  // ignore anything sent
        });
  }

  void write_part() {
    sending_ = std::move(pending_);
    pending_.reset();
    char buf[160];
    std::snprintf(
        buf, sizeof buf,
        "--%s\r\nContent-Type: image/jpeg\r\nContent-Length: %zu\r\nX-Frame-Seq: %llu\r\n\r\n",
        kBoundary, sending_->bytes.size(), static_cast<unsigned long long>(sending_->seq));
    part_head_ = buf;
    const std::array<asio::const_buffer, 3> bufs{
        asio::buffer(part_head_), asio::buffer(sending_->bytes), asio::buffer("\r\n", 2)};
    arm_write_timer();
    asio::async_write(stream_.socket(), bufs,
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        self->on_part_written(ec, true);
                      });
  }

  /// Stream writes go to the raw socket, timed by timer_: a write that does
  /// not complete within client_timeout_s drops the client (counted here, so
  /// that the aborted read and write that follow do not hide it).
  void arm_write_timer() {
    writing_ = true;
    const std::uint64_t gen = ++write_gen_;
    timer_.expires_after(timeout());
    timer_.async_wait([self = shared_from_this(), gen](const boost::system::error_code& ec) {
      // An expiry queued just before the write completed is stale: a later
      // write has its own generation.
      if (ec || gen != self->write_gen_ || !self->writing_ || self->mode_ != Mode::kStream) {
        return;
      }
      bump(self->impl_.c.client_timeouts);
      self->close();
    });
  }

  void on_part_written(beast::error_code ec, bool was_part) {
    writing_ = false;
    timer_.cancel();
    if (mode_ == Mode::kClosed) return;
    if (ec) return close();
    if (was_part) bump(impl_.c.parts_sent);
    sending_.reset();
    if (pending_) write_part();
  }

  void send_text(http::status status, const char* type, std::string body, bool allow = false) {
    auto res = std::make_shared<http::response<http::string_body>>(status, version_);
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    if (allow) res->set(http::field::allow, "GET");
    res->body() = std::move(body);
    send(std::move(res));
  }

  template <typename Body>
  void send(std::shared_ptr<http::response<Body>> res) {
    res->keep_alive(keep_alive_);
    res->prepare_payload();
    stream_.expires_after(timeout());
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
                        if (self->mode_ == Mode::kClosed) return;
                        self->stream_.expires_never();
                        if (ec == beast::error::timeout) bump(self->impl_.c.client_timeouts);
                        if (ec || !self->keep_alive_) return self->close();
                        self->read_request();
                      });
  }

  beast::tcp_stream stream_;
  Impl& impl_;
  asio::steady_timer timer_;
  bool busy_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  Mode mode_ = Mode::kRequest;
  unsigned version_ = 11;
  bool keep_alive_ = false;
  bool writing_ = false;
  std::uint64_t write_gen_ = 0;  ///< Which wait or write timer_ is timing (stale expiries).
  std::shared_ptr<const Jpeg> sending_, pending_;
  std::string head_, part_head_;
  std::array<char, 512> drain_{};
};

void LiveViewServer::Impl::remove(Session* s) {
  for (auto it = sessions.begin(); it != sessions.end(); ++it) {
    if (it->get() == s) {
      // Handlers still hold their own shared_ptr; the session dies with the last.
      sessions.erase(it);
      return;
    }
  }
}

void LiveViewServer::Impl::accept() {
  acceptor.async_accept(io, [this](beast::error_code ec, tcp::socket socket) {
    if (!acceptor.is_open()) return;
    if (!ec) {
      bump(c.connections);
      const bool busy = sessions.size() >= static_cast<std::size_t>(cfg.max_clients);
      auto s = std::make_shared<Session>(std::move(socket), *this, busy);
      sessions.push_back(s);
      c.clients_now.fetch_add(1);
      s->start();
    } else if (ec != asio::error::operation_aborted) {
      spdlog::warn("live_view: accept failed: {}", ec.message());
    }
    accept();
  });
}

void LiveViewServer::Impl::render() {
  wake_pending.store(false);
  if (!slot.take(front)) return;
  const TimeNs t0 = monotonic_now();
  view::AnnotateOptions opt;
  opt.observer_heading_rad = observer_heading_rad;
  opt.map_range_m = cfg.map_range_m;
  opt.map_size_px = cfg.map_size_px;
  opt.status_line = status_line_copy();
  if (front.bgr.cols > cfg.max_width_px) {
    opt.image_scale = static_cast<double>(cfg.max_width_px) / front.bgr.cols;
  }
  auto j = std::make_shared<Jpeg>();
  bool ok = false;
  try {
    const cv::Mat img = view::annotate(front.bgr, front.scene, opt);
    j->width_px = img.cols;
    j->height_px = img.rows;
    j->seq = front.scene.seq;
    ok = cv::imencode(".jpg", img, j->bytes, {cv::IMWRITE_JPEG_QUALITY, cfg.jpeg_quality});
  } catch (const std::exception& e) {
    spdlog::warn("live_view: frame {} not rendered: {}", front.scene.seq, e.what());
  }
  if (!ok) {
    bump(c.encode_failures);
    return;
  }
  bump(c.rendered);
  c.render_ms_last.store(static_cast<double>(monotonic_now() - t0) * 1e-6);
  latest = j;
  std::vector<std::weak_ptr<Session>> ws;
  ws.swap(waiters);
  for (const auto& w : ws) {
    if (auto s = w.lock()) s->answer_frame(j);
  }
  const std::vector<std::shared_ptr<Session>> all(sessions.begin(), sessions.end());
  for (const auto& s : all) s->deliver(j);
}

void LiveViewServer::Impl::refuse(const std::string& peer, const std::string& target,
                                  AccessVerdict v) {
  bump(c.forbidden);
  const TimeNs now = monotonic_now();
  if (last_refusal_log_ns != 0 && now - last_refusal_log_ns < from_seconds(5.0)) return;
  last_refusal_log_ns = now;
  spdlog::warn("live_view: 403 for {} (GET {}): {}; {} refused since start", peer, target,
               to_string(v), c.forbidden.load());
}

std::string LiveViewServer::Impl::status_json() const {
  const std::pair<const char*, const std::atomic<std::uint64_t>*> counters[] = {
      {"clients", &c.clients_now},
      {"streams", &c.streams_now},
      {"connections", &c.connections},
      {"rejected_busy", &c.rejected_busy},
      {"requests", &c.requests},
      {"bad_requests", &c.bad_requests},
      {"not_found", &c.not_found},
      {"client_timeouts", &c.client_timeouts},
      {"frames_offered", &c.offered},
      {"frames_skipped_no_client", &c.skipped_no_client},
      {"frames_skipped_rate", &c.skipped_rate},
      {"frames_accepted", &c.accepted},
      {"frames_replaced", &c.replaced},
      {"frames_rendered", &c.rendered},
      {"encode_failures", &c.encode_failures},
      {"frames_served", &c.parts_sent},
      {"frames_skipped_slow_client", &c.parts_skipped},
      {"frame_timeouts", &c.frame_timeouts},
      {"forbidden", &c.forbidden}};
  nlohmann::ordered_json view;
  for (const auto& [name, counter] : counters) view[name] = counter->load();
  view["render_ms_last"] = round_decimals(c.render_ms_last.load(), 3);
  nlohmann::ordered_json j;
  j["live_view"] = std::move(view);
  j["max_fps"] = round_decimals(cfg.max_fps, 6);  // the figure std::to_string printed
  if (latest) {
    j["latest_frame"] = {{"seq", latest->seq},
                         {"width_px", latest->width_px},
                         {"height_px", latest->height_px},
                         {"bytes", latest->bytes.size()}};
  }
  if (nlohmann::ordered_json d = daemon_copy(); !d.is_null()) j["daemon"] = std::move(d);
  j["status_line"] = status_line_copy();
  // A source name that is not UTF-8 (a file path) gets U+FFFD instead of failing the request.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

LiveViewServer::LiveViewServer(LiveViewConfig config, double observer_heading_rad)
    : impl_(std::make_unique<Impl>(std::move(config), observer_heading_rad)) {
  impl_->min_period_ns = static_cast<TimeNs>(0.875e9 / impl_->cfg.max_fps);
}

LiveViewServer::~LiveViewServer() { stop(); }

Status LiveViewServer::start() {
  Impl& m = *impl_;
  if (m.running.load()) return Status::ok();
  const std::string where = m.cfg.bind_address + ":" + std::to_string(m.cfg.port);
  boost::system::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(m.cfg.bind_address, ec);
  if (ec)
    return Status::error(StatusCode::kInvalidInput,
                         "live_view.bind_address '" + m.cfg.bind_address + "': " + ec.message());
  const tcp::endpoint ep(addr, static_cast<unsigned short>(m.cfg.port));
  m.acceptor.open(ep.protocol(), ec);
  if (!ec) m.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(ep, ec);
  if (!ec) m.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    boost::system::error_code ignored;
    m.acceptor.close(ignored);
    return Status::error(StatusCode::kIoError,
                         "live_view: cannot listen on " + where + ": " + ec.message());
  }
  m.bound_port = m.acceptor.local_endpoint().port();
  m.work.emplace(m.io.get_executor());
  m.accept();
  m.running.store(true);
  m.thread = std::thread([&m] {
    // Below the pipeline thread: annotation and encoding yield the CPU to it.
    // thread_nice is added to the nice value the daemon runs at (Linux: per thread).
    if (m.cfg.thread_nice > 0) {
      const auto tid = static_cast<id_t>(::gettid());
      errno = 0;
      const int now = ::getpriority(PRIO_PROCESS, tid);
      const int want = std::min(19, (errno == 0 ? now : 0) + m.cfg.thread_nice);
      if (::setpriority(PRIO_PROCESS, tid, want) != 0) {
        spdlog::warn("live_view: cannot set the view thread's nice value to {}", want);
      }
    }
    for (;;) {
      try {
        m.io.run();
        return;
      } catch (const std::exception& e) {
        spdlog::error("live_view: view thread: {} (continuing)", e.what());
      }
    }
  });
  return Status::ok();
}

void LiveViewServer::stop() {
  Impl& m = *impl_;
  if (!m.thread.joinable()) return;
  m.running.store(false);
  asio::post(m.io, [&m] {
    boost::system::error_code ec;
    m.acceptor.close(ec);
    const std::vector<std::shared_ptr<Session>> all(m.sessions.begin(), m.sessions.end());
    for (const auto& s : all) s->close();
    m.work.reset();
  });
  m.thread.join();
}

int LiveViewServer::port() const { return impl_->bound_port; }

const AccessToken& LiveViewServer::access() const { return impl_->access; }

std::string LiveViewServer::url() const {
  const std::string& a = impl_->cfg.bind_address;
  const bool v6 = a.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + a + "]" : a) + ":" + std::to_string(impl_->bound_port) + "/";
}

OfferResult LiveViewServer::offer(const cv::Mat& bgr, const pipeline::FrameOutput& out,
                                  std::uint64_t seq) {
  Impl& m = *impl_;
  bump(m.c.offered);
  if (!m.running.load(std::memory_order_acquire)) return OfferResult::kNotRunning;
  if (m.wanted.load(std::memory_order_relaxed) <= 0) {
    bump(m.c.skipped_no_client);
    return OfferResult::kNoClient;
  }
  const TimeNs now = monotonic_now();
  if (m.last_accept_ns != 0 && now - m.last_accept_ns < m.min_period_ns) {
    bump(m.c.skipped_rate);
    return OfferResult::kRateLimited;
  }
  m.last_accept_ns = now;
  const PublishResult r = m.slot.publish([&](Item& it) {
    bgr.copyTo(it.bgr);
    view::fill_scene(out, seq, it.scene);
  });
  bump(m.c.accepted);
  if (r == PublishResult::kReplaced) bump(m.c.replaced);
  if (!m.wake_pending.exchange(true)) asio::post(m.io, [&m] { m.render(); });
  return r == PublishResult::kReplaced ? OfferResult::kReplaced : OfferResult::kAccepted;
}

void LiveViewServer::set_status_line(std::string line, const std::string& daemon_json) {
  nlohmann::ordered_json daemon;  // null: no figures
  if (!daemon_json.empty()) {
    try {
      daemon = nlohmann::ordered_json::parse(daemon_json);
    } catch (const nlohmann::json::exception& e) {
      spdlog::warn("live_view: the daemon's status figures are not JSON ({}); served without them",
                   e.what());
    }
  }
  std::lock_guard<std::mutex> lock(impl_->status_mutex);
  impl_->status_line = std::move(line);
  impl_->daemon = std::move(daemon);
}

LiveViewCounters LiveViewServer::counters() const {
  const AtomicCounters& c = impl_->c;
  LiveViewCounters k;
  k.clients_now = c.clients_now.load();
  k.streams_now = c.streams_now.load();
  k.connections = c.connections.load();
  k.rejected_busy = c.rejected_busy.load();
  k.requests = c.requests.load();
  k.bad_requests = c.bad_requests.load();
  k.not_found = c.not_found.load();
  k.client_timeouts = c.client_timeouts.load();
  k.offered = c.offered.load();
  k.skipped_no_client = c.skipped_no_client.load();
  k.skipped_rate = c.skipped_rate.load();
  k.accepted = c.accepted.load();
  k.replaced = c.replaced.load();
  k.rendered = c.rendered.load();
  k.encode_failures = c.encode_failures.load();
  k.parts_sent = c.parts_sent.load();
  k.parts_skipped = c.parts_skipped.load();
  k.frame_timeouts = c.frame_timeouts.load();
  k.forbidden = c.forbidden.load();
  k.render_ms_last = c.render_ms_last.load();
  return k;
}

std::string LiveViewServer::summary() const {
  const LiveViewCounters k = counters();
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "live_view: clients=%llu streams=%llu rendered=%llu served=%llu "
      "skipped(no_client/rate/replaced/slow)=%llu/%llu/%llu/%llu render_ms=%.1f",
      static_cast<unsigned long long>(k.clients_now),
      static_cast<unsigned long long>(k.streams_now), static_cast<unsigned long long>(k.rendered),
      static_cast<unsigned long long>(k.parts_sent),
      static_cast<unsigned long long>(k.skipped_no_client),
      static_cast<unsigned long long>(k.skipped_rate), static_cast<unsigned long long>(k.replaced),
      static_cast<unsigned long long>(k.parts_skipped), k.render_ms_last);
  return buf;
}

}  // namespace twinsight::liveview
