#include "twinsight/daemon/daemon.hpp"

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <string>
#include <thread>

#include "twinsight/core/histogram.hpp"
#include "twinsight/daemon/app_config.hpp"
#include "twinsight/daemon/config_handover.hpp"
#include "twinsight/daemon/live_view_stage.hpp"
#include "twinsight/daemon/pipeline.hpp"
#include "twinsight/daemon/recording.hpp"
#include "twinsight/daemon/robot_board.hpp"
#include "twinsight/daemon/status.hpp"
#include "twinsight/io/capture_thread.hpp"
#include "twinsight/io/spsc_queue.hpp"
#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/observer_receiver.hpp"
#include "twinsight/net/observer_state.hpp"
#include "twinsight/pipeline/pose_builder.hpp"
#include "twinsight/pose/key.hpp"
#include "twinsight/pose/pose_sender.hpp"

namespace twinsight::daemon {
namespace {
namespace asio = boost::asio;

void notify(const std::string& msg) { (void)sd_notify(0, msg.c_str()); }

enum class StartResult { kStarted, kFailed };

/// Every component of one run, in dependency order: each member needs only those above it,
/// so the implicit destructor frees them in reverse. Built on the main thread before
/// io_context::run(); the components say which of their members are thread-safe.
struct Parts {
  std::unique_ptr<io::SpscQueue<Frame>> queue;
  std::unique_ptr<io::CaptureThread> capture;
  std::unique_ptr<record::Recorder> recorder;          // null when recording is disabled
  std::unique_ptr<net::HeadingReceiver> receiver;      // null when no robots are configured
  std::unique_ptr<net::ObserverStore> observer_store;  // null unless observer.mode is state
  std::unique_ptr<net::ObserverReceiver> observer_rx;  // ditto
  std::unique_ptr<pose::PoseSender> sender;            // null when pose_output is disabled
  std::unique_ptr<liveview::LiveViewServer> view;      // null when live_view is disabled
  std::unique_ptr<Pipeline> pipeline;
};

/// Previous counter values, for per-period deltas.
struct Totals {
  TimeNs at_ns = 0;
  std::uint64_t frames_in = 0, frames_out = 0, drops = 0, total_ns = 0;
  std::vector<std::uint64_t> stage_runs, stage_ns;
  std::uint64_t packets_in = 0, packets_out = 0, packets_bad = 0, packets_unknown = 0;
};

}  // namespace

/// Everything of one run (threads and ownership: daemon.hpp).
class Daemon::Impl {
 public:
  Impl(DaemonOptions opt, std::shared_ptr<const AppConfig> cfg)
      : opt_(std::move(opt)),
        signals_(io_, SIGINT, SIGTERM, SIGHUP),
        handover_(cfg),
        status_timer_(io_),
        watchdog_timer_(io_),
        run_for_timer_(io_) {}

  ~Impl() {
    stop_threads();
    stop_inputs();
  }

  int run() {
    const std::shared_ptr<const AppConfig> cfg = handover_.current();
    arm_signals();
    spdlog::info("twinsightd starting: config {}", cfg->file);
    if (start_components(*cfg) == StartResult::kFailed) return 2;
    p_.capture->start();
    pipeline_thread_ = std::thread([this] { pipeline_loop(*p_.pipeline, *p_.queue); });
    start_ = last_ = sample_totals();
    schedule_status();
    arm_run_for_timer();
    notify("READY=1\nSTATUS=streaming from " + p_.capture->describe());
    start_watchdog();
    spdlog::info("ready: {} -> queue({}) -> pipeline ({} stages)", p_.capture->describe(),
                 p_.queue->capacity(), p_.pipeline->stage_count());

    io_.run();

    notify("STOPPING=1");
    stop_threads();
    log_final_status();
    stop_inputs();
    spdlog::info(
        "stopped: {} frames captured, {} processed, {} dropped, {} source failures, "
        "{} skipped by the source (seq gaps; {} seq restarts)",
        p_.capture->frames(), p_.pipeline->stats().frames.load(), p_.queue->dropped(),
        p_.capture->read_failures() + p_.capture->open_failures(), p_.capture->seq_gaps(),
        p_.capture->seq_restarts());
    finish_latency();
    return exit_code_;
  }

 private:
  /// Start-up, in dependency order; a failure is logged (naming the key and value) and
  /// leaves what was built to the destructor.
  StartResult start_components(const AppConfig& cfg) {
    if (open_source(cfg) == StartResult::kFailed) return StartResult::kFailed;
    // Recording (docs/recording.md); built before the receiver, which taps into it.
    p_.recorder = start_recorder(cfg);
    start_heading_receiver(cfg);
    start_observer(cfg);
    if (open_pose_sender(cfg) == StartResult::kFailed) return StartResult::kFailed;
    if (open_live_view(cfg) == StartResult::kFailed) return StartResult::kFailed;
    make_pipeline(cfg);
    return StartResult::kStarted;
  }

  StartResult open_source(const AppConfig& cfg) {
    io::MadeSource made = io::make_source(cfg.source);
    if (!made.source) {
      spdlog::error("source.uri '{}': {}", cfg.source.uri, made.status.message);
      return StartResult::kFailed;
    }
    p_.queue = std::make_unique<io::SpscQueue<Frame>>(
        static_cast<std::size_t>(cfg.pipeline.queue_capacity_frames));
    p_.capture = std::make_unique<io::CaptureThread>(std::move(made.source), *p_.queue,
                                                     io::capture_options(cfg.source));
    if (const Status s = p_.capture->open_now(); !s.is_ok()) {
      spdlog::error("cannot open source.uri '{}' at start-up: {}", cfg.source.uri, s.message);
      return StartResult::kFailed;
    }
    spdlog::info("source {} open", p_.capture->describe());
    return StartResult::kStarted;
  }

  /// Heading input: bound only when the team is configured (only configured senders are
  /// accepted, so with none there is nothing to receive).
  void start_heading_receiver(const AppConfig& cfg) {
    if (cfg.heading_receiver.robots.empty()) return;
    p_.receiver = std::make_unique<net::HeadingReceiver>(io_, cfg.heading_receiver);
    if (p_.recorder) tap_datagrams(*p_.receiver, *p_.recorder);
    p_.receiver->start();
    spdlog::info("heading receiver on {}:{} for {} robots", cfg.heading_receiver.bind_address,
                 p_.receiver->local_endpoint().port(), cfg.heading_receiver.robots.size());
  }

  /// Pose output: the team key must be private to us (refused otherwise).
  StartResult open_pose_sender(const AppConfig& cfg) {
    if (!cfg.pose_output.enabled) return StartResult::kStarted;
    p_.sender = std::make_unique<pose::PoseSender>(io_, cfg.pose_output,
                                                   pose::load_team_key(cfg.pose_output.key_file));
    if (const Status st = p_.sender->open(); !st.is_ok()) {
      spdlog::error("pose_output: {}", st.message);
      return StartResult::kFailed;
    }
    spdlog::info("pose output to {}:{} via {}", cfg.pose_output.group, cfg.pose_output.port,
                 cfg.pose_output.interface_address);
    return StartResult::kStarted;
  }

  /// Live view (off by default): an HTTP server on its own thread.
  StartResult open_live_view(const AppConfig& cfg) {
    if (!cfg.live_view.enabled) return StartResult::kStarted;
    p_.view = std::make_unique<liveview::LiveViewServer>(cfg.live_view,
                                                         cfg.camera.observer_heading_rad);
    if (const Status st = p_.view->start(); !st.is_ok()) {
      spdlog::error("{}", st.message);
      return StartResult::kFailed;
    }
    log_live_view_access(*p_.view);
    return StartResult::kStarted;
  }

  void make_pipeline(const AppConfig& cfg) {
    p_.pipeline = std::make_unique<Pipeline>(handover_.current(), handover_.generation());
    add_default_stages(*p_.pipeline, cfg, p_.receiver.get(), p_.observer_store.get());
    if (p_.view) p_.pipeline->add_stage(make_live_view_stage(*p_.view));
    pose::PoseSender* out = p_.sender.get();
    p_.pipeline->set_output([this, out](const FrameResult& result) {
      robot_board_.publish(result.out.robots);
      if (out == nullptr) {
        record_latency(result.captured_ns, monotonic_now());  // output off: the pipeline's end
        return;
      }
      if (out->send(pipeline::build_pose_packet(result.out, result.observer.observer)) ==
          pose::SendResult::kQueued) {
        packets_out_.fetch_add(1, std::memory_order_relaxed);
        record_latency(result.captured_ns, 0);  // stamped once the datagram is on the socket
      }
    });
  }

  void arm_run_for_timer() {
    if (opt_.run_for_s <= 0.0) return;
    run_for_timer_.expires_after(std::chrono::duration_cast<asio::steady_timer::duration>(
        std::chrono::duration<double>(opt_.run_for_s)));
    run_for_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      spdlog::info("--run-for-s {} elapsed, stopping", opt_.run_for_s);
      stop(0);
    });
  }

  /// Closes the queue (the pipeline thread drains and ends) and joins. Idempotent.
  void stop_threads() {
    if (p_.capture) p_.capture->stop();
    if (pipeline_thread_.joinable()) pipeline_thread_.join();
  }

  /// Stops the network thread's inputs, then the recorder (no more datagrams reach it), then
  /// the live view. Idempotent.
  void stop_inputs() {
    if (p_.receiver) p_.receiver->stop();
    if (p_.observer_rx) p_.observer_rx->stop();
    if (p_.recorder) p_.recorder->stop();
    if (p_.view) p_.view->stop();
  }

  void pipeline_loop(Pipeline& pipeline, io::SpscQueue<Frame>& queue) {
    Frame f;
    std::uint64_t seen = pipeline.config_generation();
    std::uint64_t processed = 0;
    for (;;) {
      const bool latest = pipeline.config().pipeline.consume == ConsumePolicy::kNewest;
      if (queue.wait_pop(f, latest) != io::PopResult::kItem) break;
      if (auto next = handover_.take_if_newer(seen)) {
        pipeline.apply_config(std::move(next), seen);
        spdlog::info("pipeline: config generation {} in effect from frame {}", seen, f.seq);
      }
      if (p_.recorder) record_frame(*p_.recorder, f, pipeline.config());
      pipeline.process(f);
      if (opt_.run_for_frames > 0 && ++processed == opt_.run_for_frames) {
        asio::post(io_, [this] {
          spdlog::info("--run-for-frames {} processed, stopping", opt_.run_for_frames);
          stop(0);
        });
        return;  // exactly N frames; the queue is closed by capture.stop() on the way out
      }
    }
    asio::post(io_, [this] {
      if (stopping_) return;
      spdlog::info("source ended (source.on_end: stop), stopping");
      stop(0);
    });
  }

  void stop(int code) {
    if (stopping_) return;
    stopping_ = true;
    exit_code_ = code;
    boost::system::error_code ec;
    signals_.cancel(ec);
    status_timer_.cancel();
    watchdog_timer_.cancel();
    run_for_timer_.cancel();
    io_.stop();
  }

  void arm_signals() {
    signals_.async_wait([this](const boost::system::error_code& ec, int sig) {
      if (ec) return;
      if (sig == SIGHUP) {
        reload();
        arm_signals();
        return;
      }
      spdlog::info("received {}, stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      stop(0);
    });
  }

  void reload() {
    const std::shared_ptr<const AppConfig> running = handover_.current();
    if (!opt_.config_given && running->file == kEmbeddedConfigName) {
      spdlog::warn("reload: running on the embedded default; no file to re-read");
      return;
    }
    notify("RELOADING=1");
    spdlog::debug("reload: re-reading {} (running generation {})", running->file,
                  handover_.generation());
    const ReloadPlan plan = plan_reload_file(*running, running->file);
    spdlog::debug("reload: {} tunable changes, {} needing a restart", plan.changed.size(),
                  plan.needs_restart.size());
    switch (plan.outcome) {
      case ReloadPlan::Outcome::kRejected:
        spdlog::error("reload rejected, keeping the running config (generation {}): {}",
                      handover_.generation(), plan.error);
        break;
      case ReloadPlan::Outcome::kUnchanged:
        spdlog::info("reload: {} unchanged", running->file);
        break;
      case ReloadPlan::Outcome::kApply: {
        for (const std::string& r : plan.needs_restart) {
          spdlog::warn("reload: needs restart, not applied: {}", r);
        }
        if (plan.changed.empty()) break;
        const std::uint64_t gen = handover_.publish(plan.config);
        for (const std::string& c : plan.changed) spdlog::info("reload: generation {}: {}", gen, c);
        apply_logging(*plan.config);
        spdlog::info("reload: generation {} published; tunables apply from the next frame", gen);
        break;
      }
    }
    notify("READY=1");
  }

  void apply_logging(const AppConfig& cfg) {
    const std::string& level = opt_.log_level.empty() ? cfg.logging.level : opt_.log_level;
    spdlog::set_level(spdlog::level::from_str(level));
    spdlog::debug("reload: log level {}{}, status every {} s", level,
                  opt_.log_level.empty() ? "" : " (--log-level)", cfg.logging.status_period_s);
  }

  Totals sample_totals() const {
    Totals t;
    t.at_ns = monotonic_now();
    t.frames_in = p_.capture->frames();
    const PipelineStats& ps = p_.pipeline->stats();
    t.frames_out = ps.frames.load();
    t.total_ns = ps.total_ns.load();
    t.drops = p_.queue->dropped();
    for (const StageCounters& c : ps.stages) {
      t.stage_runs.push_back(c.runs.load());
      t.stage_ns.push_back(c.total_ns.load());
    }
    t.packets_out = packets_out_.load(std::memory_order_relaxed);
    if (p_.receiver) {
      const net::HeadingReceiverCounters c = p_.receiver->counters();
      t.packets_in = c.datagrams;
      t.packets_unknown = c.unknown_sender;
      t.packets_bad = c.bad_header + c.unknown_topic + c.bad_type + c.bad_fragment + c.too_large +
                      c.bad_payload + c.bad_message + c.inbox_overflow;
    }
    if (p_.observer_rx) {
      const net::ObserverReceiverCounters c = p_.observer_rx->counters();
      t.packets_in += c.datagrams;
      t.packets_unknown += c.unknown_sender;
      t.packets_bad += c.bad_total();
    }
    if (p_.sender) t.packets_bad += p_.sender->counters().send_errors;
    return t;
  }

  void schedule_status() {
    const double period_s = handover_.current()->logging.status_period_s;
    status_timer_.expires_after(std::chrono::duration_cast<asio::steady_timer::duration>(
        std::chrono::duration<double>(period_s)));
    status_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      log_status();
      schedule_status();
    });
  }

  /// The figures between two samples of the counters (Asio thread).
  StatusSample make_sample(const Totals& from, const Totals& now, StatusKind kind) const {
    StatusSample s;
    s.kind = kind;
    s.source = p_.capture->describe();
    if (s.source.size() > 40) s.source = s.source.substr(0, 37) + "...";  // one line
    s.capture_state = io::to_string(p_.capture->state());
    s.period_s = to_seconds(now.at_ns - from.at_ns);
    s.frames_in = now.frames_in - from.frames_in;
    s.frames_out = now.frames_out - from.frames_out;
    s.drops = now.drops - from.drops;
    s.drops_total = now.drops;
    s.src_gaps_total = p_.capture->seq_gaps();
    s.source_failures_total = p_.capture->read_failures() + p_.capture->open_failures();
    const double frames = static_cast<double>(s.frames_out);
    s.total_ms =
        frames > 0 ? static_cast<double>(now.total_ns - from.total_ns) * 1e-6 / frames : 0.0;
    const PipelineStats& ps = p_.pipeline->stats();
    for (std::size_t i = 0; i < now.stage_runs.size(); ++i) {
      const std::uint64_t runs =
          now.stage_runs[i] - (i < from.stage_runs.size() ? from.stage_runs[i] : 0);
      const std::uint64_t ns = now.stage_ns[i] - (i < from.stage_ns.size() ? from.stage_ns[i] : 0);
      s.stage_ms.emplace_back(
          ps.stages[i].name,
          runs ? static_cast<double>(ns) * 1e-6 / static_cast<double>(runs) : 0.0);
    }
    s.packets_in = now.packets_in - from.packets_in;
    s.packets_out = now.packets_out - from.packets_out;
    s.packets_bad = now.packets_bad - from.packets_bad;
    s.packets_unknown = now.packets_unknown - from.packets_unknown;
    s.config_generation = handover_.generation();
    s.source_reopens_total = p_.capture->reopens();
    if (p_.receiver) {
      s.unknown_senders_total = p_.receiver->counters().unknown_sender;
      s.heading_streams =
          p_.receiver->streams(now.at_ns, handover_.current()->heading_store.stale_after_ms);
    }
    if (p_.sender) s.send_errors_total = p_.sender->counters().send_errors;
    for (const RobotSighting& r : robot_board_.snapshot())
      s.robots.push_back(seen_at(r, now.at_ns));
    s.observer = observer_status();
    s.latency_total = summarize(latency_total_);
    s.latency = kind == StatusKind::kFinal ? s.latency_total : summarize(latency_period_);
    return s;
  }

  void log_status() {
    const Totals now = sample_totals();
    const StatusSample s = make_sample(last_, now, StatusKind::kPeriodic);
    latency_period_.reset();
    last_ = now;
    const std::string status_line = format_status(s) + recording_status(p_.recorder.get());
    spdlog::info("{}", status_line);
    log_stream_changes(s.heading_streams);
    if (p_.receiver && spdlog::should_log(spdlog::level::debug)) {
      log_receiver_counters(p_.receiver->counters());
    }
    if (p_.view) {
      p_.view->set_status_line(status_line, format_status_json(s));
      spdlog::info("{}", p_.view->summary());
    }
    if (p_.capture->state() == io::CaptureState::kReopening) {
      spdlog::warn("source {} is being reopened: {}", p_.capture->describe(), p_.capture->last_error());
    }
    notify("STATUS=" + format_systemd_status(s));
  }

  /// At stop (Asio thread, after the pipeline thread has ended): the whole run in one line.
  void log_final_status() {
    const StatusSample s = make_sample(start_, sample_totals(), StatusKind::kFinal);
    spdlog::info("{}{}", format_status(s), recording_status(p_.recorder.get()));
  }

  /// Start-up: where the live view is and what a browser needs to open it.
  static void log_live_view_access(const liveview::LiveViewServer& view) {
    const liveview::AccessToken& a = view.access();
    switch (a.source) {
      case liveview::TokenSource::kNone:
        spdlog::info("live view on {} (loopback only: no access token)", view.url());
        break;
      case liveview::TokenSource::kConfigured:
        spdlog::info(
            "live view on {} (access token from live_view.access_token: open {}?token=...)",
            view.url(), view.url());
        break;
      case liveview::TokenSource::kGenerated:
        spdlog::info(
            "live view on {} beyond loopback; access token generated for this run: open "
            "{}?token={}",
            view.url(), view.url(), a.token);
        break;
    }
  }

  /// Debug, once per status period at most: robots whose stream went stale or fresh again.
  void log_stream_changes(const std::vector<net::HeadingStream>& streams) {
    const double stale_ms = handover_.current()->heading_store.stale_after_ms;
    for (const net::HeadingStream& h : streams) {
      const auto it = stream_states_.try_emplace(h.robot_id, net::StreamState::kNeverHeard).first;
      const net::StreamState was = it->second;
      it->second = h.state;
      if (h.state == was) continue;
      if (h.state == net::StreamState::kStale) {
        spdlog::debug("heading stream of robot {} is stale: newest heading {:.0f} ms old (> {} ms)",
                      h.robot_id, h.age_ms, stale_ms);
      } else if (was == net::StreamState::kStale) {
        spdlog::debug("heading stream of robot {} is fresh again: {:.1f} Hz, newest {:.0f} ms old",
                      h.robot_id, h.rate_hz, h.age_ms);
      } else {
        spdlog::debug("heading stream of robot {} started: {:.1f} Hz", h.robot_id, h.rate_hz);
      }
    }
  }

  /// Debug, once per status period: the receiver's counters since start, every outcome.
  static void log_receiver_counters(const net::HeadingReceiverCounters& c) {
    spdlog::debug(
        "heading receiver totals: datagrams={} unknown_sender={} headings={} reassembled={} "
        "fragments_stored={} dup={} rejected={} repeated_counter={} stale_counter={} "
        "evicted={} counter_resets={} bad_header={} unknown_topic={} bad_type={} "
        "bad_fragment={} too_large={} bad_payload={} bad_message={} inbox_overflow={} "
        "socket_errors={}",
        c.datagrams, c.unknown_sender, c.headings, c.reassembled, c.fragments_stored,
        c.dropped_duplicate, c.dropped_rejected, c.dropped_repeated_counter,
        c.dropped_stale_counter, c.dropped_incomplete_evicted, c.counter_resets, c.bad_header,
        c.unknown_topic, c.bad_type, c.bad_fragment, c.too_large, c.bad_payload, c.bad_message,
        c.inbox_overflow, c.socket_errors);
  }

  /// Start-up: binds the observer socket (throws naming address and port) and taps the
  /// observer's own heading stream; before io_.run(), so no handler runs yet. Nothing with
  /// observer.mode static.
  void start_observer(const AppConfig& cfg) {
    if (cfg.observer.mode != net::ObserverMode::kState) return;
    p_.observer_store = std::make_unique<net::ObserverStore>(cfg.observer.store);
    p_.observer_rx = std::make_unique<net::ObserverReceiver>(io_, cfg.observer, *p_.observer_store);
    p_.observer_rx->start();
    if (p_.receiver && cfg.observer.own_robot_id >= 0) {
      tap_own_heading(*p_.receiver, *p_.observer_store);
    }
    spdlog::info("observer state on {}:{} (own robot id {})", cfg.observer.bind_address,
                 p_.observer_rx->local_endpoint().port(), cfg.observer.own_robot_id);
  }

  /// The observer's own heading stream (heading_receiver, own_robot_id) into its store, on
  /// the network thread.
  void tap_own_heading(net::HeadingReceiver& rx, net::ObserverStore& store) {
    rx.set_heading_tap(handover_.current()->observer.own_robot_id,
                       [&store](const net::HeadingUpdate& u) {
                         net::ObserverValues v;
                         v.heading_rad = u.heading_rad;
                         (void)store.add(net::ObserverInput::kHeading, u.recv_ns,
                                         u.sender_stamp_ns, v);
                       });
  }

  /// The observer's inputs since start (Asio thread; the store and receiver are thread-safe).
  ObserverStatus observer_status() const {
    ObserverStatus o;
    if (!p_.observer_store) return o;
    o.mode = ObserverStatus::Mode::kState;
    const net::ObserverStoreCounters c = p_.observer_store->counters();
    o.frames = c.samples;
    for (std::size_t i = 0; i < net::kObserverInputs; ++i) {
      o.last[i] = c.inputs[i].last_status;
      o.stale_frames[i] = c.inputs[i].frames_stale;
      o.missing_frames[i] = c.inputs[i].frames_missing;
      o.samples[i] = c.inputs[i].added;
    }
    if (p_.observer_rx) {
      const net::ObserverReceiverCounters r = p_.observer_rx->counters();
      o.datagrams = r.datagrams;
      o.bad = r.bad_total();
      o.unknown_sender = r.unknown_sender;
    }
    return o;
  }

  /// Pipeline thread: hands one frame's capture-to-output latency to the Asio thread, which
  /// owns the histograms. done_ns == 0: the end is stamped there, after the pose datagram
  /// posted just before (same io_context, FIFO) was handed to the socket.
  void record_latency(TimeNs captured_ns, TimeNs done_ns) {
    if (captured_ns == 0) return;
    asio::post(io_, [this, captured_ns, done_ns] {
      const TimeNs end = done_ns != 0 ? done_ns : monotonic_now();
      const double ms = static_cast<double>(end - captured_ns) * 1e-6;
      latency_period_.add(ms);
      latency_total_.add(ms);
    });
  }

  static StatusSample::Latency summarize(const Histogram& h) {
    return {h.count(), h.percentile(0.5), h.percentile(0.99), h.max()};
  }

  /// Asio thread, at exit: logs the totals and writes logging.latency_histogram_path.
  void finish_latency() {
    const StatusSample::Latency t = summarize(latency_total_);
    spdlog::info(
        "latency capture -> output over {} frames: p50 {:.2f} ms, p99 {:.2f} ms, max "
        "{:.2f} ms",
        t.count, t.p50_ms, t.p99_ms, t.max_ms);
    const std::string& path = handover_.current()->logging.latency_histogram_path;
    if (path.empty()) return;
    if (const std::string err = write_histogram_csv_file(latency_total_, "ms", path);
        !err.empty()) {
      spdlog::error("logging.latency_histogram_path: {}", err);
    } else {
      spdlog::info("latency histogram written to {}", path);
    }
  }

  void start_watchdog() {
    std::uint64_t usec = 0;
    if (sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return;
    watchdog_period_ = std::chrono::microseconds(usec / 2);
    spdlog::info("systemd watchdog: {} ms; fed while the pipeline makes progress", usec / 1000);
    feed_watchdog();
  }

  void feed_watchdog() {
    // Healthy: the pipeline thread is idle (waiting for a frame) or its current
    // frame started less than watchdog_stall_s ago. A stuck frame withholds
    // WATCHDOG=1 and systemd restarts the service.
    const TimeNs busy = p_.pipeline->stats().busy_since_ns.load();
    const double stall_s = handover_.current()->pipeline.watchdog_stall_s;
    if (busy == 0 || to_seconds(monotonic_now() - busy) < stall_s) {
      notify("WATCHDOG=1");
    } else {
      spdlog::error("pipeline stuck on one frame for {:.1f} s: withholding WATCHDOG=1",
                    to_seconds(monotonic_now() - busy));
    }
    watchdog_timer_.expires_after(watchdog_period_);
    watchdog_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) feed_watchdog();
    });
  }

  DaemonOptions opt_;
  asio::io_context io_;  // outlives every component bound to it (p_ below)
  asio::signal_set signals_;
  ConfigHandover handover_;
  asio::steady_timer status_timer_;
  asio::steady_timer watchdog_timer_;
  asio::steady_timer run_for_timer_;
  std::chrono::microseconds watchdog_period_{0};
  std::atomic<std::uint64_t> packets_out_{0};  // written by the pipeline thread's output
  RobotBoard robot_board_;  // written by the pipeline thread, read by the Asio thread
  Parts p_;
  std::thread pipeline_thread_;  // joined by stop_threads() before p_ is torn down
  Totals start_;  // at start: the final status covers the whole run
  Totals last_;
  std::map<int, net::StreamState> stream_states_;  // as of the last status (Asio thread only)
  // Capture-to-output latency, ms, 0.1 ms bins up to 500 ms (Asio thread only).
  Histogram latency_period_{0.1, 5000};
  Histogram latency_total_{0.1, 5000};
  bool stopping_ = false;  // Asio thread only
  int exit_code_ = 0;
};



Daemon::Daemon(DaemonOptions options, std::shared_ptr<const AppConfig> config)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(config))) {}
Daemon::~Daemon() = default;
int Daemon::run() { return impl_->run(); }

}  // namespace twinsight::daemon
