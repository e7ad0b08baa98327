#include "twinsight/pose/pose_sender.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/post.hpp>
#include <vector>

#include "multicast.hpp"
#include "twinsight/core/time.hpp"

namespace twinsight::pose {

namespace asio = boost::asio;
using asio::ip::udp;

struct PoseSender::State {
  explicit State(asio::io_context& io) : socket(io) {}
  udp::socket socket;  ///< Network thread only (after open()).
  udp::endpoint destination;
  std::atomic<std::uint64_t> pending{0};
  std::atomic<std::uint64_t> queued{0};
  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::uint64_t> send_errors{0};
  std::atomic<std::uint64_t> encode_errors{0};
  std::atomic<std::uint64_t> dropped{0};
};

namespace {
void check_pose_output(const config::Map& m, PoseOutputConfig& c) {
  std::string error;
  if (!detail::parse_group(c.group, m.where("group"), error)) {
    m.fail("group", "an IPv4 multicast address (224.0.0.0/4, e.g. 239.255.43.21)");
  }
  if (!detail::parse_interface(c.interface_address, m.where("interface_address"), error)) {
    m.fail("interface_address", "an IPv4 interface address, or empty for the system default");
  }
  if (c.enabled && c.key_file.empty()) m.fail("key_file", "a key file path when enabled");
}
}  // namespace

const config::Section<PoseOutputConfig>& pose_output_config_schema() {
  using P = PoseOutputConfig;
  static const auto s =
      config::Section<P>()
          .flag("enabled", &P::enabled, "true needs key_file (mode 0600; refused if group/others "
                                        "can read it)")
          .text("group", &P::group, "IPv4 multicast group")
          .number("port", &P::port, 1, 65535, "", "UDP port")
          .number("ttl", &P::ttl, 0, 255, "hops", "multicast TTL")
          .text("interface_address", &P::interface_address,
                "outgoing interface address (the robot's Wi-Fi address on a robot)")
          .flag("loopback", &P::loopback, "also deliver to listeners on this machine")
          .text("key_file", &P::key_file, "team HMAC key, hex or raw, >= 16 bytes")
          .number("team_id", &P::team_id, 0, 65535, "", "")
          .number("observer_id", &P::observer_id, 0, 65535, "", "")
          .number("fault_fail_every_n_sends", &P::fault_fail_every_n_sends, 0, 1'000'000, "",
                  "fault injection: every Nth datagram goes to port 0 and fails in the socket "
                  "(counted; 0 = off)")
          .check(check_pose_output);
  return s;
}

PoseOutputConfig parse_pose_output_config(const config::Map& m) {
  return pose_output_config_schema().parse(m);
}

std::uint64_t PoseSender::default_first_seq() {
  return static_cast<std::uint64_t>(realtime_now() / 1000);
}

PoseSender::PoseSender(asio::io_context& io, PoseOutputConfig config, TeamKey key,
                       std::uint64_t first_seq)
    : config_(std::move(config)),
      key_(std::move(key)),
      state_(std::make_shared<State>(io)),
      next_seq_(first_seq) {}

PoseSender::~PoseSender() = default;

Status PoseSender::open() {
  if (open_.load(std::memory_order_acquire)) return Status::ok();
  std::string error;
  const auto group = detail::parse_group(config_.group, "pose_output.group", error);
  if (!group) return Status::error(StatusCode::kInvalidInput, error);
  const auto iface =
      detail::parse_interface(config_.interface_address, "pose_output.interface_address", error);
  if (!iface) return Status::error(StatusCode::kInvalidInput, error);
  if (config_.port < 1 || config_.port > 65535) {
    return Status::error(
        StatusCode::kInvalidInput,
        "pose_output.port: " + std::to_string(config_.port) + " is not in [1, 65535]");
  }
  if (config_.ttl < 0 || config_.ttl > 255) {
    return Status::error(StatusCode::kInvalidInput,
                         "pose_output.ttl: " + std::to_string(config_.ttl) + " is not in [0, 255]");
  }
  if (key_.size() < kMinKeySize) {
    return Status::error(StatusCode::kInvalidInput,
                         "pose_output.key_file: team key has " + std::to_string(key_.size()) +
                             " bytes, expected at least " + std::to_string(kMinKeySize));
  }
  udp::socket& s = state_->socket;
  boost::system::error_code ec;
  const auto fail = [&](const std::string& what) {
    const std::string msg = "pose_output: " + what + ": " + ec.message();
    boost::system::error_code ignored;
    s.close(ignored);
    return Status::error(StatusCode::kIoError, msg);
  };
  s.open(udp::v4(), ec);
  if (ec) return fail("cannot open a UDP socket");
  s.set_option(asio::ip::multicast::hops(config_.ttl), ec);
  if (ec) return fail("cannot set ttl " + std::to_string(config_.ttl));
  s.set_option(asio::ip::multicast::enable_loopback(config_.loopback), ec);
  if (ec) return fail("cannot set loopback");
  if (!iface->is_unspecified()) {
    s.set_option(asio::ip::multicast::outbound_interface(*iface), ec);
    if (ec) {
      return fail("cannot send through interface_address '" + config_.interface_address +
                  "' (is it an address of this machine?)");
    }
  }
  s.non_blocking(true, ec);
  if (ec) return fail("cannot make the socket non-blocking");
  state_->destination = udp::endpoint(*group, static_cast<unsigned short>(config_.port));
  open_.store(true, std::memory_order_release);
  return Status::ok();
}

SendResult PoseSender::send(PosePacket packet) {
  State& st = *state_;
  if (!open_.load(std::memory_order_acquire)) {
    st.dropped.fetch_add(1, std::memory_order_relaxed);
    return SendResult::kNotOpen;
  }
  if (st.pending.load(std::memory_order_relaxed) >= kMaxPending) {
    st.dropped.fetch_add(1, std::memory_order_relaxed);
    return SendResult::kQueueFull;
  }
  packet.version = kWireVersion;
  packet.team_id = static_cast<std::uint16_t>(config_.team_id);
  packet.observer_id = static_cast<std::uint16_t>(config_.observer_id);
  if (packet.robots.size() > kMaxRobots) {
    st.encode_errors.fetch_add(1, std::memory_order_relaxed);
    return SendResult::kEncodeError;
  }
  packet.seq = next_seq_.fetch_add(1, std::memory_order_relaxed);
  auto bytes = std::make_shared<std::vector<std::uint8_t>>();
  if (encode(packet, key_.data(), key_.size(), *bytes) != EncodeResult::kOk) {
    st.encode_errors.fetch_add(1, std::memory_order_relaxed);
    return SendResult::kEncodeError;
  }
  st.pending.fetch_add(1, std::memory_order_relaxed);
  const std::uint64_t n = st.queued.fetch_add(1, std::memory_order_relaxed) + 1;
  const bool fail = config_.fault_fail_every_n_sends > 0 &&
                    n % static_cast<std::uint64_t>(config_.fault_fail_every_n_sends) == 0;
  asio::post(st.socket.get_executor(), [state = state_, bytes, fail]() {
    State& s = *state;
    const udp::endpoint to = fail ? udp::endpoint(s.destination.address(), 0) : s.destination;
    s.socket.async_send_to(asio::buffer(*bytes), to,
                           [state, bytes](const boost::system::error_code& ec, std::size_t n) {
                             if (ec || n != bytes->size()) {
                               state->send_errors.fetch_add(1, std::memory_order_relaxed);
                             } else {
                               state->sent.fetch_add(1, std::memory_order_relaxed);
                             }
                             state->pending.fetch_sub(1, std::memory_order_relaxed);
                           });
  });
  return SendResult::kQueued;
}

PoseSenderCounters PoseSender::counters() const {
  const State& st = *state_;
  PoseSenderCounters c;
  c.queued = st.queued.load(std::memory_order_relaxed);
  c.sent = st.sent.load(std::memory_order_relaxed);
  c.send_errors = st.send_errors.load(std::memory_order_relaxed);
  c.encode_errors = st.encode_errors.load(std::memory_order_relaxed);
  c.dropped = st.dropped.load(std::memory_order_relaxed);
  return c;
}

std::uint64_t PoseSender::next_seq() const { return next_seq_.load(std::memory_order_relaxed); }

}  // namespace twinsight::pose
