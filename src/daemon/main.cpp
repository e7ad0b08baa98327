// twinsightd: wires the threads (DESIGN.md section 2):
//   capture thread -> SpscQueue<Frame> -> pipeline thread
//   main thread = the one boost::asio io_context: signals, timers (status,
//   watchdog, --run-for-s), sd_notify, and (lead) the UDP heading receiver and
//   the pose sender.
// Start-up failures (bad config, source that cannot be opened) log a clear
// message and return 2; at run time failures are logged, counted and survived.
#include "twinsight/daemon/main.hpp"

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

constexpr const char* kUsage =
    "usage: twinsightd [--config FILE] [--log-level LEVEL] [--run-for-s SECONDS]\n"
    "                  [--run-for-frames N]\n"
    "       twinsightd --check-config FILE\n"
    "\n"
    "  --config FILE       config file (default: /etc/twinsight/twinsight.yaml when it exists,\n"
    "                      otherwise the embedded default, a copy of config/twinsight.yaml)\n"
    "  --check-config FILE validate FILE and exit: 0 valid (prints OK), 2 invalid\n"
    "  --log-level LEVEL   trace|debug|info|warn|error|critical|off (overrides logging.level)\n"
    "  --run-for-s SECONDS stop cleanly after SECONDS (demos, tests)\n"
    "  --run-for-frames N  stop cleanly once the pipeline has processed N frames (tests that\n"
    "                      must not depend on the machine's speed, e.g. under TSan)\n"
    "\n"
    "Signals: SIGTERM/SIGINT stop (exit 0); SIGHUP re-reads the config file.\n"
    "Exit codes: 0 clean stop, 2 bad command line, bad config or start-up failure.\n";

struct Options {
  std::string config_path;  // empty: default path or embedded
  bool config_given = false;
  std::string check_path;
  std::string log_level;  // empty: from config
  double run_for_s = 0.0;
  std::uint64_t run_for_frames = 0;  // 0: no frame limit
  bool help = false;
};

bool valid_level(const std::string& l) {
  for (const char* v : {"trace", "debug", "info", "warn", "error", "critical", "off"}) {
    if (l == v) return true;
  }
  return false;
}

/// Returns an error message, empty on success.
std::string parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    std::string val;
    bool has_val = false;
    if (const auto eq = a.find('='); a.starts_with("--") && eq != std::string::npos) {
      val = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_val = true;
    }
    auto value = [&](std::string& out) -> bool {
      if (has_val) {
        out = val;
        return true;
      }
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--config" || a == "-c") {
      if (!value(o.config_path)) return a + " needs a file";
      o.config_given = true;
    } else if (a == "--check-config") {
      if (!value(o.check_path)) return a + " needs a file";
    } else if (a == "--log-level") {
      if (!value(o.log_level) || !valid_level(o.log_level)) {
        return "--log-level needs one of trace, debug, info, warn, error, critical, off";
      }
    } else if (a == "--run-for-s") {
      std::string s;
      char* end = nullptr;
      if (!value(s)) return "--run-for-s needs a number of seconds";
      o.run_for_s = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0' || !(o.run_for_s > 0.0) || o.run_for_s > 1e7) {
        return "--run-for-s: got '" + s + "', expected seconds in (0, 1e7]";
      }
    } else if (a == "--run-for-frames") {
      std::string s;
      char* end = nullptr;
      if (!value(s)) return "--run-for-frames needs a number of frames";
      const long long n = std::strtoll(s.c_str(), &end, 10);
      if (end == s.c_str() || *end != '\0' || n < 1 || n > 1'000'000'000) {
        return "--run-for-frames: got '" + s + "', expected frames in [1, 1e9]";
      }
      o.run_for_frames = static_cast<std::uint64_t>(n);
    } else {
      return "unknown argument '" + std::string(argv[i]) + "'";
    }
  }
  return {};
}

void setup_logging() {
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e [%l] %v");
  spdlog::flush_on(spdlog::level::trace);  // line by line into the journal / a pipe
}

void notify(const std::string& msg) { (void)sd_notify(0, msg.c_str()); }

/// Previous counter values, for per-period deltas.
struct Totals {
  TimeNs at_ns = 0;
  std::uint64_t frames_in = 0, frames_out = 0, drops = 0, total_ns = 0;
  std::vector<std::uint64_t> stage_runs, stage_ns;
  std::uint64_t packets_in = 0, packets_out = 0, packets_bad = 0, packets_unknown = 0;
};

class Daemon {
 public:
  Daemon(Options opt, std::shared_ptr<const AppConfig> cfg)
      : opt_(std::move(opt)),
        signals_(io_, SIGINT, SIGTERM, SIGHUP),
        handover_(cfg),
        status_timer_(io_),
        watchdog_timer_(io_),
        run_for_timer_(io_) {}

  int run() {
    const std::shared_ptr<const AppConfig> cfg = handover_.current();
    arm_signals();
    spdlog::info("twinsightd starting: config {}", cfg->file);

    io::MadeSource made = io::make_source(cfg->source);
    if (!made.source) {
      spdlog::error("source.uri '{}': {}", cfg->source.uri, made.status.message);
      return 2;
    }
    io::SpscQueue<Frame> queue(static_cast<std::size_t>(cfg->pipeline.queue_capacity_frames));
    queue_ = &queue;
    io::CaptureThread capture(std::move(made.source), queue, io::capture_options(cfg->source));
    capture_ = &capture;
    if (const Status s = capture.open_now(); !s.is_ok()) {
      spdlog::error("cannot open source.uri '{}' at start-up: {}", cfg->source.uri, s.message);
      return 2;
    }
    spdlog::info("source {} open", capture.describe());
    // Recording (docs/recording.md); declared before the receiver, which taps into it.
    std::unique_ptr<record::Recorder> recorder = start_recorder(*cfg);
    recorder_ = recorder.get();
    // Heading input: bound only when the team is configured (only configured
    // senders are accepted, so with none there is nothing to receive).
    std::unique_ptr<net::HeadingReceiver> receiver = start_receiver(*cfg, recorder.get());
    receiver_ = receiver.get();
    // Observer state (observer.mode state): a walking robot's heading, head and field pose.
    const ObserverInputs observer = start_observer(*cfg, receiver.get());
    // Pose output: the team key must be private to us (refused otherwise).
    std::unique_ptr<pose::PoseSender> sender;
    if (!start_sender(*cfg, sender)) return 2;
    sender_ = sender.get();

    // Live view (off by default): an HTTP server on its own thread.
    std::unique_ptr<liveview::LiveViewServer> view;
    if (!start_live_view(*cfg, view)) return 2;
    live_view_ = view.get();

    Pipeline pipeline(cfg, handover_.generation());
    add_default_stages(pipeline, *cfg, receiver.get(), observer.store.get());
    if (view) pipeline.add_stage(make_live_view_stage(*view));
    set_pose_output(pipeline, sender.get());
    pipeline_ = &pipeline;

    capture.start();
    std::thread pipeline_thread([&] { pipeline_loop(pipeline, queue); });

    start_ = last_ = sample_totals();
    schedule_status();
    if (opt_.run_for_s > 0.0) arm_run_for();
    notify("READY=1\nSTATUS=streaming from " + capture.describe());
    start_watchdog();
    spdlog::info("ready: {} -> queue({}) -> pipeline ({} stages)", capture.describe(),
                 queue.capacity(), pipeline.stage_count());

    io_.run();

    notify("STOPPING=1");
    capture.stop();  // closes the queue: the pipeline thread drains and ends
    pipeline_thread.join();
    log_final_status();
    if (receiver) receiver->stop();
    if (observer.receiver) observer.receiver->stop();
    observer_rx_ = nullptr;
    observer_store_ = nullptr;
    if (recorder) recorder->stop();  // the network thread has stopped: no more datagrams
    recorder_ = nullptr;
    receiver_ = nullptr;
    if (view) view->stop();
    live_view_ = nullptr;
    sender_ = nullptr;
    log_stopped(capture, pipeline, queue);
    finish_latency();
    capture_ = nullptr;
    pipeline_ = nullptr;
    queue_ = nullptr;
    return exit_code_;
  }

 private:
  // Heading input: bound only when the team is configured (only configured
  // senders are accepted, so with none there is nothing to receive).
  std::unique_ptr<net::HeadingReceiver> start_receiver(const AppConfig& cfg,
                                                       record::Recorder* recorder) {
    std::unique_ptr<net::HeadingReceiver> receiver;
    if (cfg.heading_receiver.robots.empty()) return receiver;
    receiver = std::make_unique<net::HeadingReceiver>(io_, cfg.heading_receiver);
    if (recorder != nullptr) tap_datagrams(*receiver, *recorder);
    receiver->start();
    spdlog::info("heading receiver on {}:{} for {} robots", cfg.heading_receiver.bind_address,
                 receiver->local_endpoint().port(), cfg.heading_receiver.robots.size());
    return receiver;
  }

  // Pose output: the team key must be private to us (refused otherwise). False (logged)
  // when the sender cannot open.
  bool start_sender(const AppConfig& cfg, std::unique_ptr<pose::PoseSender>& sender) {
    if (!cfg.pose_output.enabled) return true;
    sender = std::make_unique<pose::PoseSender>(io_, cfg.pose_output,
                                                pose::load_team_key(cfg.pose_output.key_file));
    if (const Status st = sender->open(); !st.is_ok()) {
      spdlog::error("pose_output: {}", st.message);
      return false;
    }
    spdlog::info("pose output to {}:{} via {}", cfg.pose_output.group, cfg.pose_output.port,
                 cfg.pose_output.interface_address);
    return true;
  }

  // Live view (off by default): an HTTP server on its own thread. False (logged) when it
  // cannot start.
  static bool start_live_view(const AppConfig& cfg,
                              std::unique_ptr<liveview::LiveViewServer>& view) {
    if (!cfg.live_view.enabled) return true;
    view =
        std::make_unique<liveview::LiveViewServer>(cfg.live_view, cfg.camera.observer_heading_rad);
    if (const Status st = view->start(); !st.is_ok()) {
      spdlog::error("{}", st.message);
      return false;
    }
    log_live_view_access(*view);
    return true;
  }

  // Each result goes to the robot board, then as a pose packet to `out` (none: the
  // latency is stamped at the pipeline's end). Runs on the pipeline thread.
  void set_pose_output(Pipeline& pipeline, pose::PoseSender* out) {
    pipeline.set_output([this, out](const FrameResult& result) {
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

  static void log_stopped(const io::CaptureThread& capture, const Pipeline& pipeline,
                          const io::SpscQueue<Frame>& queue) {
    spdlog::info(
        "stopped: {} frames captured, {} processed, {} dropped, {} source failures, "
        "{} skipped by the source (seq gaps; {} seq restarts)",
        capture.frames(), pipeline.stats().frames.load(), queue.dropped(),
        capture.read_failures() + capture.open_failures(), capture.seq_gaps(),
        capture.seq_restarts());
  }

  // Stops the daemon (exit 0) once --run-for-s has passed.
  void arm_run_for() {
    run_for_timer_.expires_after(std::chrono::duration_cast<asio::steady_timer::duration>(
        std::chrono::duration<double>(opt_.run_for_s)));
    run_for_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      spdlog::info("--run-for-s {} elapsed, stopping", opt_.run_for_s);
      stop(0);
    });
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
      if (recorder_ != nullptr) record_frame(*recorder_, f, pipeline.config());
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
    t.frames_in = capture_->frames();
    const PipelineStats& ps = pipeline_->stats();
    t.frames_out = ps.frames.load();
    t.total_ns = ps.total_ns.load();
    t.drops = queue_->dropped();
    for (const StageCounters& c : ps.stages) {
      t.stage_runs.push_back(c.runs.load());
      t.stage_ns.push_back(c.total_ns.load());
    }
    t.packets_out = packets_out_.load(std::memory_order_relaxed);
    if (receiver_ != nullptr) {
      const net::HeadingReceiverCounters c = receiver_->counters();
      t.packets_in = c.datagrams;
      t.packets_unknown = c.unknown_sender;
      t.packets_bad = c.bad_header + c.unknown_topic + c.bad_type + c.bad_fragment + c.too_large +
                      c.bad_payload + c.bad_message + c.inbox_overflow;
    }
    if (observer_rx_ != nullptr) {
      const net::ObserverReceiverCounters c = observer_rx_->counters();
      t.packets_in += c.datagrams;
      t.packets_unknown += c.unknown_sender;
      t.packets_bad += c.bad_total();
    }
    if (sender_ != nullptr) t.packets_bad += sender_->counters().send_errors;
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
    s.source = capture_->describe();
    if (s.source.size() > 40) s.source = s.source.substr(0, 37) + "...";  // one line
    s.capture_state = io::to_string(capture_->state());
    s.period_s = to_seconds(now.at_ns - from.at_ns);
    s.frames_in = now.frames_in - from.frames_in;
    s.frames_out = now.frames_out - from.frames_out;
    s.drops = now.drops - from.drops;
    s.drops_total = now.drops;
    s.src_gaps_total = capture_->seq_gaps();
    s.source_failures_total = capture_->read_failures() + capture_->open_failures();
    const double frames = static_cast<double>(s.frames_out);
    s.total_ms =
        frames > 0 ? static_cast<double>(now.total_ns - from.total_ns) * 1e-6 / frames : 0.0;
    const PipelineStats& ps = pipeline_->stats();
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
    s.source_reopens_total = capture_->reopens();
    if (receiver_ != nullptr) {
      s.unknown_senders_total = receiver_->counters().unknown_sender;
      s.heading_streams =
          receiver_->streams(now.at_ns, handover_.current()->heading_store.stale_after_ms);
    }
    if (sender_ != nullptr) s.send_errors_total = sender_->counters().send_errors;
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
    const std::string status_line = format_status(s) + recording_status(recorder_);
    spdlog::info("{}", status_line);
    log_stream_changes(s.heading_streams);
    if (receiver_ != nullptr && spdlog::should_log(spdlog::level::debug)) {
      log_receiver_counters(receiver_->counters());
    }
    if (live_view_ != nullptr) {
      live_view_->set_status_line(status_line, format_status_json(s));
      spdlog::info("{}", live_view_->summary());
    }
    if (capture_->state() == io::CaptureState::kReopening) {
      spdlog::warn("source {} is being reopened: {}", capture_->describe(), capture_->last_error());
    }
    notify("STATUS=" + format_systemd_status(s));
  }

  /// At stop (Asio thread, after the pipeline thread has ended): the whole run in one line.
  void log_final_status() {
    const StatusSample s = make_sample(start_, sample_totals(), StatusKind::kFinal);
    spdlog::info("{}{}", format_status(s), recording_status(recorder_));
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

  /// A walking observer's store and receiver (both null with observer.mode static).
  struct ObserverInputs {
    std::unique_ptr<net::ObserverStore> store;
    std::unique_ptr<net::ObserverReceiver> receiver;
  };
  /// Start-up: binds the observer socket (throws naming address and port) and taps the
  /// observer's own heading stream; before io_.run(), so no handler runs yet.
  ObserverInputs start_observer(const AppConfig& cfg, net::HeadingReceiver* heading_rx) {
    ObserverInputs in;
    if (cfg.observer.mode != net::ObserverMode::kState) return in;
    in.store = std::make_unique<net::ObserverStore>(cfg.observer.store);
    in.receiver = std::make_unique<net::ObserverReceiver>(io_, cfg.observer, *in.store);
    in.receiver->start();
    if (heading_rx != nullptr && cfg.observer.own_robot_id >= 0) {
      tap_own_heading(*heading_rx, *in.store);
    }
    spdlog::info("observer state on {}:{} (own robot id {})", cfg.observer.bind_address,
                 in.receiver->local_endpoint().port(), cfg.observer.own_robot_id);
    observer_store_ = in.store.get();
    observer_rx_ = in.receiver.get();
    return in;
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
    if (observer_store_ == nullptr) return o;
    o.mode = ObserverStatus::Mode::kState;
    const net::ObserverStoreCounters c = observer_store_->counters();
    o.frames = c.samples;
    for (std::size_t i = 0; i < net::kObserverInputs; ++i) {
      o.last[i] = c.inputs[i].last_status;
      o.stale_frames[i] = c.inputs[i].frames_stale;
      o.missing_frames[i] = c.inputs[i].frames_missing;
      o.samples[i] = c.inputs[i].added;
    }
    if (observer_rx_ != nullptr) {
      const net::ObserverReceiverCounters r = observer_rx_->counters();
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
    const TimeNs busy = pipeline_->stats().busy_since_ns.load();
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

  Options opt_;
  asio::io_context io_;
  asio::signal_set signals_;
  ConfigHandover handover_;
  asio::steady_timer status_timer_;
  asio::steady_timer watchdog_timer_;
  asio::steady_timer run_for_timer_;
  std::chrono::microseconds watchdog_period_{0};
  std::atomic<std::uint64_t> packets_out_{0};  // written by the pipeline thread's output
  io::CaptureThread* capture_ = nullptr;
  net::HeadingReceiver* receiver_ = nullptr;       // null when no robots are configured
  net::ObserverStore* observer_store_ = nullptr;   // null unless observer.mode is state
  net::ObserverReceiver* observer_rx_ = nullptr;   // ditto
  pose::PoseSender* sender_ = nullptr;             // null when pose_output is disabled
  liveview::LiveViewServer* live_view_ = nullptr;  // null when live_view is disabled
  record::Recorder* recorder_ = nullptr;           // null when recording is disabled
  Pipeline* pipeline_ = nullptr;
  io::SpscQueue<Frame>* queue_ = nullptr;
  Totals start_;  // at start: the final status covers the whole run
  Totals last_;
  std::map<int, net::StreamState> stream_states_;  // as of the last status (Asio thread only)
  RobotBoard robot_board_;  // written by the pipeline thread, read by the Asio thread
  // Capture-to-output latency, ms, 0.1 ms bins up to 500 ms (Asio thread only).
  Histogram latency_period_{0.1, 5000};
  Histogram latency_total_{0.1, 5000};
  bool stopping_ = false;  // Asio thread only
  int exit_code_ = 0;
};

}  // namespace

int daemon_main(int argc, char** argv) {
  // Until the signal_set takes over (Daemon::run), an early SIGHUP must not
  // kill the process (its default action): ignore it.
  std::signal(SIGHUP, SIG_IGN);
  Options opt;
  if (const std::string err = parse_args(argc, argv, opt); !err.empty()) {
    std::fprintf(stderr, "twinsightd: %s\n\n%s", err.c_str(), kUsage);
    return 2;
  }
  if (opt.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!opt.check_path.empty()) {
    const std::string err = check_config_file(opt.check_path);
    if (err.empty()) {
      std::printf("%s: OK\n", opt.check_path.c_str());
      return 0;
    }
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  setup_logging();
  // The pipeline thread runs single-threaded (DESIGN.md section 2): no OpenCV
  // worker pool competing with the capture and network threads on 2 cores.
  cv::setNumThreads(0);
  std::shared_ptr<AppConfig> cfg;
  try {
    std::error_code ec;
    if (opt.config_given) {
      cfg = std::make_shared<AppConfig>(load_app_config(opt.config_path));
    } else if (std::filesystem::exists(kDefaultConfigPath, ec)) {
      opt.config_path = kDefaultConfigPath;
      opt.config_given = true;
      cfg = std::make_shared<AppConfig>(load_app_config(opt.config_path));
    } else {
      cfg = std::make_shared<AppConfig>(
          load_app_config_text(embedded_default_config(), kEmbeddedConfigName));
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  spdlog::set_level(
      spdlog::level::from_str(opt.log_level.empty() ? cfg->logging.level : opt.log_level));
  spdlog::debug(
      "config loaded: {}: source {}, {} robots on the heading receiver, {} robot ids to identify, "
      "observer {}, pose output {}, live view {}, status every {} s",
      cfg->file, cfg->source.uri, cfg->heading_receiver.robots.size(),
      cfg->identifier.robot_ids.size(),
      cfg->observer.mode == net::ObserverMode::kState ? "state" : "static",
      cfg->pose_output.enabled ? "on" : "off", cfg->live_view.enabled ? "on" : "off",
      cfg->logging.status_period_s);
  try {
    Daemon d(opt, cfg);
    return d.run();
  } catch (const std::exception& e) {
    spdlog::critical("start-up failed: {}", e.what());
    return 2;
  }
}

}  // namespace twinsight::daemon
