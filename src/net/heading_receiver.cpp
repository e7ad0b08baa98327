#include "twinsight/net/heading_receiver.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <set>
#include <stdexcept>
#include <utility>

#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {
constexpr std::size_t kRecvBufferBytes = 65536;  // > any UDP datagram: oversize is detectable
// Stamps kept per robot stream: a 30 Hz robot fills 60 in a 2 s window; a configured sender
// flooding at 10 kHz keeps its memory bounded (window_rate_hz is told what was let go of).
constexpr std::size_t kMaxStreamStamps = 4096;

asio::ip::address normalise(const asio::ip::address& a) {
  if (a.is_v6() && a.to_v6().is_v4_mapped()) {
    return asio::ip::make_address_v4(asio::ip::v4_mapped, a.to_v6());
  }
  return a;
}
}  // namespace

struct HeadingReceiver::AtomicCounters {
  std::atomic<std::uint64_t> datagrams{0}, unknown_sender{0}, socket_errors{0}, headings{0},
      inbox_overflow{0}, bad_message{0};
  // Indexed by PushResult.
  std::array<std::atomic<std::uint64_t>, 12> push{};
  static_assert(static_cast<std::size_t>(PushResult::kStaleCounter) + 1 == 12);
  std::atomic<std::uint64_t> evicted{0}, counter_resets{0};
};

HeadingReceiverConfig parse_heading_receiver_config(const config::Map& m) {
  HeadingReceiverConfig c;
  m.read("bind_address", c.bind_address);
  {
    boost::system::error_code ec;
    asio::ip::make_address(c.bind_address, ec);
    if (ec) m.fail("bind_address", "an IPv4 or IPv6 address");
  }
  m.read("port", c.port, 0, 65535);
  m.read("inbox_capacity", c.inbox_capacity, 1, 1 << 20);
  m.read("receive_buffer_bytes", c.receive_buffer_bytes, 0, 1 << 28);
  m.read("log_interval_ms", c.log_interval_ms, 0.0, 3.6e6);
  m.read("rate_window_ms", c.rate_window_ms, 100.0, 600000.0);
  if (m.has("reassembly")) c.reassembly = parse_reassembler_config(m.map("reassembly"));
  std::set<int> ids;
  std::set<std::pair<std::string, int>> endpoints;
  for (const config::Map& r : m.list("robots")) {
    RobotEndpoint e;
    r.read("id", e.id, 0, 1000000);
    r.read("address", e.address);
    r.read("port", e.port, 0, 65535);
    if (!r.has("id")) r.fail("id", "a robot id (required)");
    boost::system::error_code ec;
    const auto a = asio::ip::make_address(e.address, ec);
    if (ec) r.fail("address", "an IPv4 or IPv6 address");
    if (!ids.insert(e.id).second) r.fail("id", "an id not used by another robot");
    if (!endpoints.insert({normalise(a).to_string(), e.port}).second) {
      r.fail("port", "an address/port pair not used by another robot");
    }
    r.finish();
    c.robots.push_back(e);
  }
  m.finish();
  return c;
}

HeadingReceiver::HeadingReceiver(asio::io_context& io, HeadingReceiverConfig cfg, Clock clock)
    : cfg_(std::move(cfg)),
      clock_(std::move(clock)),
      socket_(io),
      buf_(kRecvBufferBytes),
      c_(std::make_unique<AtomicCounters>()) {
  const std::vector<TopicSpec> topics = {
      {std::string(kRobotHeadingTopic), std::string(kRobotHeadingType), kRobotHeadingMd5}};
  for (const RobotEndpoint& r : cfg_.robots) {
    boost::system::error_code ec;
    const auto a = asio::ip::make_address(r.address, ec);
    if (ec) throw std::invalid_argument("net::HeadingReceiver: robot " + std::to_string(r.id) +
                                        ": bad address '" + r.address + "'");
    if (r.port < 0 || r.port > 65535) {
      throw std::invalid_argument("net::HeadingReceiver: robot " + std::to_string(r.id) +
                                  ": bad port " + std::to_string(r.port));
    }
    senders_.push_back(
        {r.id, normalise(a), static_cast<std::uint16_t>(r.port),
         Reassembler(cfg_.reassembly, topics), 0,
         StreamWindow(static_cast<TimeNs>(cfg_.rate_window_ms * 1e6), kMaxStreamStamps)});
  }
  boost::system::error_code ec;
  const auto bind_addr = asio::ip::make_address(cfg_.bind_address, ec);
  const std::string where = cfg_.bind_address + ":" + std::to_string(cfg_.port);
  if (ec) throw std::runtime_error("net::HeadingReceiver: bad bind address " + where);
  const udp::endpoint ep(bind_addr, static_cast<std::uint16_t>(cfg_.port));
  socket_.open(ep.protocol(), ec);
  if (!ec) socket_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec && cfg_.receive_buffer_bytes > 0) {
    socket_.set_option(asio::socket_base::receive_buffer_size(cfg_.receive_buffer_bytes), ec);
  }
  if (!ec) socket_.bind(ep, ec);
  if (ec) throw std::runtime_error("net::HeadingReceiver: cannot bind " + where + ": " + ec.message());
  local_ = socket_.local_endpoint(ec);
}

HeadingReceiver::~HeadingReceiver() {
  boost::system::error_code ec;
  socket_.close(ec);
}

void HeadingReceiver::start() {
  asio::post(socket_.get_executor(), [this] { arm(); });
}

void HeadingReceiver::stop() {
  asio::post(socket_.get_executor(), [this] {
    boost::system::error_code ec;
    socket_.close(ec);
  });
}

void HeadingReceiver::arm() {
  if (!socket_.is_open()) return;
  socket_.async_receive_from(asio::buffer(buf_), from_,
                             [this](const boost::system::error_code& ec, std::size_t n) {
                               on_receive(ec, n);
                             });
}

void HeadingReceiver::on_receive(const boost::system::error_code& ec, std::size_t n) {
  if (ec == asio::error::operation_aborted || !socket_.is_open()) return;
  const TimeNs now = clock_();
  if (ec) {
    c_->socket_errors.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogSocket, now, "receive error: " + ec.message());
  } else {
    try {
      handle_datagram(n, now);
    } catch (const std::exception& e) {  // only std::bad_alloc is possible; never escape
      c_->socket_errors.fetch_add(1, std::memory_order_relaxed);
      log_limited(kLogSocket, now, std::string("datagram handling failed: ") + e.what());
    }
  }
  arm();
}

HeadingReceiver::Sender* HeadingReceiver::find_sender(const udp::endpoint& from) {
  const auto addr = normalise(from.address());
  Sender* any_port = nullptr;
  for (Sender& s : senders_) {
    if (s.address != addr) continue;
    if (s.port == from.port()) return &s;
    if (s.port == 0 && any_port == nullptr) any_port = &s;
  }
  return any_port;
}

void HeadingReceiver::handle_datagram(std::size_t n, TimeNs now) {
  c_->datagrams.fetch_add(1, std::memory_order_relaxed);
  Sender* s = find_sender(from_);
  if (tap_) tap_(std::span<const std::uint8_t>(buf_.data(), n), now, from_, s ? s->robot_id : -1);
  if (s == nullptr) {
    c_->unknown_sender.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogUnknownSender, now,
                "datagram from unknown sender " + from_.address().to_string() + ":" +
                    std::to_string(from_.port()));
    return;
  }
  if (++s->datagrams == 1) {
    spdlog::debug("heading receiver: robot {}: first datagram, from {}:{}", s->robot_id,
                  from_.address().to_string(), from_.port());
  }
  const ReassemblerCounters before = s->reassembler.counters();
  CompletedMessage msg;
  const PushResult r =
      s->reassembler.push(std::span<const std::uint8_t>(buf_.data(), n), now, msg);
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
  const TimeNs interval = static_cast<TimeNs>(cfg_.log_interval_ms * 1e6);
  if (last_log_ns_[kind] != 0 && now - last_log_ns_[kind] < interval) {
    ++suppressed_[kind];
    return;
  }
  if (suppressed_[kind] > 0) {
    spdlog::warn("heading receiver: {} (and {} similar since the last report)", what,
                 suppressed_[kind]);
  } else {
    spdlog::warn("heading receiver: {}", what);
  }
  suppressed_[kind] = 0;
  last_log_ns_[kind] = now == 0 ? 1 : now;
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
