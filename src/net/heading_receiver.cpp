#include "twinsight/net/heading_receiver.hpp"

#include <spdlog/spdlog.h>

#include <set>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {
constexpr std::string_view kLogWho = "heading receiver";
// Stamps kept per robot stream: a 30 Hz robot fills 60 in a 2 s window; a configured sender
// flooding at 10 kHz keeps its memory bounded (window_rate_hz is told what was let go of).
constexpr std::size_t kMaxStreamStamps = 4096;
}  // namespace

struct HeadingReceiver::AtomicCounters {
  std::atomic<std::uint64_t> datagrams{0}, unknown_sender{0}, socket_errors{0}, headings{0},
      inbox_overflow{0}, bad_message{0};
  // Indexed by PushResult.
  std::array<std::atomic<std::uint64_t>, 12> push{};
  static_assert(static_cast<std::size_t>(PushResult::kStaleCounter) + 1 == 12);
  std::atomic<std::uint64_t> evicted{0}, counter_resets{0};
};

void check_address(const config::Map& m, const std::string& key, const std::string& value) {
  boost::system::error_code ec;
  asio::ip::make_address(value, ec);
  if (ec) m.fail(key, "an IPv4 or IPv6 address");
}

namespace {

const config::Section<RobotEndpoint>& robot_endpoint_schema() {
  using R = RobotEndpoint;
  static const auto s =
      config::Section<R>()
          .number("id", &R::id, 0, 1000000, "", "the robot's team id (required)")
          .text("address", &R::address, "its IP address")
          .number("port", &R::port, 0, 65535, "", "its source port (0 = any)")
          .check([](const config::Map& r, R& e) {
            if (!r.has("id")) r.fail("id", "a robot id (required)");
            check_address(r, "address", e.address);
          });
  return s;
}

/// No two robots share an id or an address/port pair.
void check_unique_robots(const config::Map& m, const HeadingReceiverConfig& c) {
  if (!m.has("robots")) return;
  const std::vector<config::Map> items = m.list("robots");
  std::set<int> ids;
  std::set<std::pair<std::string, int>> endpoints;
  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    const RobotEndpoint& e = c.robots[i];
    if (!ids.insert(e.id).second) items[i].fail("id", "an id not used by another robot");
    const auto a = asio::ip::make_address(e.address);
    if (!endpoints.insert({normalise_address(a).to_string(), e.port}).second) {
      items[i].fail("port", "an address/port pair not used by another robot");
    }
  }
}

}  // namespace

const config::Section<HeadingReceiverConfig>& heading_receiver_config_schema() {
  using H = HeadingReceiverConfig;
  static const auto s =
      config::Section<H>()
          .text("bind_address", &H::bind_address, "local address")
          .check([](const config::Map& m, H& c) { check_address(m, "bind_address", c.bind_address); })
          .number("port", &H::port, 0, 65535, "", "UDP port (the robots' launch files use 17001)")
          .number("inbox_capacity", &H::inbox_capacity, 1, 1 << 20, "headings",
                  "held between two drains; newer ones dropped")
          .number("receive_buffer_bytes", &H::receive_buffer_bytes, 0, 1 << 28, "bytes",
                  "SO_RCVBUF (0 = system default)")
          .number("log_interval_ms", &H::log_interval_ms, 0.0, 3.6e6, "ms",
                  "rate limit of warnings, per kind")
          .number("rate_window_ms", &H::rate_window_ms, 100.0, 600000.0, "ms",
                  "window of the per-robot heading rate in the status line")
          .section("reassembly", &H::reassembly, reassembler_config_schema(),
                   "NimbRo fragment reassembly")
          .list("robots", &H::robots, robot_endpoint_schema(),
                "only these senders are accepted; none: no receiver")
          .check(check_unique_robots);
  return s;
}

HeadingReceiverConfig parse_heading_receiver_config(const config::Map& m) {
  return heading_receiver_config_schema().parse(m);
}

std::vector<HeadingReceiver::Sender> HeadingReceiver::make_senders(
    const HeadingReceiverConfig& cfg) {
  const std::vector<TopicSpec> topics = {
      {std::string(kRobotHeadingTopic), std::string(kRobotHeadingType), kRobotHeadingMd5}};
  std::vector<Sender> senders;
  for (const RobotEndpoint& r : cfg.robots) {
    boost::system::error_code ec;
    const auto a = asio::ip::make_address(r.address, ec);
    if (ec) throw std::invalid_argument("net::HeadingReceiver: robot " + std::to_string(r.id) +
                                        ": bad address '" + r.address + "'");
    if (r.port < 0 || r.port > 65535) {
      throw std::invalid_argument("net::HeadingReceiver: robot " + std::to_string(r.id) +
                                  ": bad port " + std::to_string(r.port));
    }
    senders.push_back(
        {r.id, normalise_address(a), static_cast<std::uint16_t>(r.port),
         Reassembler(cfg.reassembly, topics), 0,
         StreamWindow(static_cast<TimeNs>(cfg.rate_window_ms * 1e6), kMaxStreamStamps)});
  }
  return senders;
}

HeadingReceiver::HeadingReceiver(asio::io_context& io, HeadingReceiverConfig cfg, Clock clock)
    : cfg_(std::move(cfg)),
      senders_(make_senders(cfg_)),
      c_(std::make_unique<AtomicCounters>()),
      socket_(
          io,
          {"net::HeadingReceiver", cfg_.bind_address, cfg_.port, cfg_.receive_buffer_bytes},
          std::move(clock),
          [this](std::span<const std::uint8_t> bytes, const udp::endpoint& from, TimeNs now) {
            handle_datagram(bytes, from, now);
          },
          [this](const std::string& what, TimeNs now) { on_socket_error(what, now); }) {}

HeadingReceiver::~HeadingReceiver() = default;

void HeadingReceiver::start() { socket_.start(); }

void HeadingReceiver::stop() { socket_.stop(); }

void HeadingReceiver::on_socket_error(const std::string& what, TimeNs now) {
  c_->socket_errors.fetch_add(1, std::memory_order_relaxed);
  log_limited(kLogSocket, now, what);
}

void HeadingReceiver::handle_datagram(std::span<const std::uint8_t> bytes,
                                      const udp::endpoint& from, TimeNs now) {
  c_->datagrams.fetch_add(1, std::memory_order_relaxed);
  Sender* s = match_sender(senders_, from);
  if (tap_) tap_(bytes, now, from, s ? s->robot_id : -1);
  if (s == nullptr) {
    c_->unknown_sender.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogUnknownSender, now,
                "datagram from unknown sender " + from.address().to_string() + ":" +
                    std::to_string(from.port()));
    return;
  }
  if (++s->datagrams == 1) {
    spdlog::debug("heading receiver: robot {}: first datagram, from {}:{}", s->robot_id,
                  from.address().to_string(), from.port());
  }
  const ReassemblerCounters before = s->reassembler.counters();
  CompletedMessage msg;
  const PushResult r = s->reassembler.push(bytes, now, msg);
  c_->push[static_cast<std::size_t>(r)].fetch_add(1, std::memory_order_relaxed);
  const ReassemblerCounters& after = s->reassembler.counters();
  if (after.dropped_incomplete_evicted != before.dropped_incomplete_evicted) {
    c_->evicted.fetch_add(after.dropped_incomplete_evicted - before.dropped_incomplete_evicted,
                          std::memory_order_relaxed);
  }
  if (after.counter_resets != before.counter_resets) {
    c_->counter_resets.fetch_add(after.counter_resets - before.counter_resets,
                                 std::memory_order_relaxed);
  }
  switch (r) {
    case PushResult::kComplete: break;
    case PushResult::kPending:
    case PushResult::kDuplicateFragment:
    case PushResult::kRepeatedCounter:
    case PushResult::kStaleCounter:
    case PushResult::kRejectedFragment:
      return;  // normal on a lossy network
    default:
      log_limited(kLogBadData, now,
                  "robot " + std::to_string(s->robot_id) + ": dropped datagram: " + to_string(r));
      return;
  }
  RobotHeadingMsg h;
  const RobotHeadingResult hr = deserialize(msg.payload, h);
  if (hr != RobotHeadingResult::kOk) {
    c_->bad_message.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogBadData, now,
                "robot " + std::to_string(s->robot_id) + ": bad RobotHeading: " + to_string(hr));
    return;
  }
  deliver(*s,
          {s->robot_id, msg.last_recv_ns, stamp_ns(h), static_cast<double>(h.heading),
           msg.topic_msg_counter},
          now);
}

void HeadingReceiver::deliver(Sender& s, const HeadingUpdate& u, TimeNs now) {
  if (heading_tap_ && u.robot_id == heading_tap_id_) heading_tap_(u);
  {
    const std::lock_guard<std::mutex> lock(streams_mutex_);
    s.stream.add(u.recv_ns);
  }
  bool overflow = false;
  {
    const std::lock_guard<std::mutex> lock(inbox_mutex_);
    if (inbox_.size() >= static_cast<std::size_t>(cfg_.inbox_capacity)) {
      overflow = true;
    } else {
      inbox_.push_back(u);
    }
  }
  if (overflow) {
    c_->inbox_overflow.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogOverflow, now, "heading inbox full (is the pipeline draining it?)");
  } else {
    c_->headings.fetch_add(1, std::memory_order_relaxed);
  }
}

void HeadingReceiver::log_limited(LogKind kind, TimeNs now, const std::string& what) {
  warn_limited(logs_[kind], now, static_cast<TimeNs>(cfg_.log_interval_ms * 1e6), kLogWho, what);
}

std::size_t HeadingReceiver::drain(std::vector<HeadingUpdate>& out) {
  std::vector<HeadingUpdate> got;
  {
    const std::lock_guard<std::mutex> lock(inbox_mutex_);
    got.swap(inbox_);
  }
  out.insert(out.end(), got.begin(), got.end());
  return got.size();
}

std::size_t HeadingReceiver::drain(HeadingStore& store) {
  std::vector<HeadingUpdate> got;
  drain(got);
  std::size_t accepted = 0;
  for (const HeadingUpdate& u : got) {
    const AddResult r = store.add(u.robot_id, u.recv_ns, u.sender_stamp_ns, u.heading_rad);
    if (r == AddResult::kOk || r == AddResult::kClockReset) ++accepted;
  }
  return accepted;
}

HeadingReceiverCounters HeadingReceiver::counters() const {
  const auto ld = [](const std::atomic<std::uint64_t>& a) {
    return a.load(std::memory_order_relaxed);
  };
  const auto p = [&](PushResult r) { return ld(c_->push[static_cast<std::size_t>(r)]); };
  HeadingReceiverCounters c;
  c.datagrams = ld(c_->datagrams);
  c.unknown_sender = ld(c_->unknown_sender);
  c.socket_errors = ld(c_->socket_errors);
  c.headings = ld(c_->headings);
  c.inbox_overflow = ld(c_->inbox_overflow);
  c.bad_message = ld(c_->bad_message);
  c.fragments_stored = p(PushResult::kPending);
  c.reassembled = p(PushResult::kComplete);
  c.bad_header = p(PushResult::kBadHeader);
  c.unknown_topic = p(PushResult::kUnknownTopic);
  c.bad_type = p(PushResult::kBadType);
  c.dropped_duplicate = p(PushResult::kDuplicateFragment);
  c.dropped_rejected = p(PushResult::kRejectedFragment);
  c.bad_fragment = p(PushResult::kBadFragment);
  c.too_large = p(PushResult::kTooLarge);
  c.bad_payload = p(PushResult::kBadPayload);
  c.dropped_repeated_counter = p(PushResult::kRepeatedCounter);
  c.dropped_stale_counter = p(PushResult::kStaleCounter);
  c.dropped_incomplete_evicted = ld(c_->evicted);
  c.counter_resets = ld(c_->counter_resets);
  return c;
}

std::vector<HeadingStream> HeadingReceiver::streams(TimeNs now_ns, double stale_after_ms) const {
  std::vector<HeadingStream> out;
  out.reserve(senders_.size());
  const std::lock_guard<std::mutex> lock(streams_mutex_);
  for (const Sender& s : senders_) out.push_back(s.stream.at(s.robot_id, now_ns, stale_after_ms));
  return out;
}

}  // namespace twinsight::net
