#include "twinsight/net/observer_receiver.hpp"

#include <stdexcept>
#include <string_view>
#include <utility>

#include "twinsight/net/heading_receiver.hpp"
#include "twinsight/net/joint_state.hpp"
#include "twinsight/net/observer_datagram.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {
constexpr std::string_view kLogWho = "observer receiver";

std::string endpoint_text(const udp::endpoint& e) {
  return e.address().to_string() + ":" + std::to_string(e.port());
}

}  // namespace

struct ObserverReceiver::AtomicCounters {
  std::atomic<std::uint64_t> datagrams{0}, unknown_sender{0}, socket_errors{0}, joint_states{0},
      headings{0}, observer_datagrams{0}, bad_nimbro{0}, bad_joint_state{0}, missing_joint{0},
      bad_heading{0}, bad_observer_datagram{0}, rejected_values{0};
};

namespace {

const config::Choices<ObserverMode> kObserverModes = {{"static", ObserverMode::kStatic},
                                                      {"state", ObserverMode::kState}};

const config::Section<ObserverSenderEndpoint>& sender_schema() {
  using E = ObserverSenderEndpoint;
  static const auto s =
      config::Section<E>()
          .text("address", &E::address, "the sender's address (required)")
          .check([](const config::Map& m, E& e) {
            if (!m.has("address")) m.fail("address", "a sender address (required)");
            check_address(m, "address", e.address);
          })
          .number("port", &E::port, 0, 65535, "", "its source port (0 = any)");
  return s;
}

void check_joints(const config::Map& m, ObserverConfig& c) {
  if (c.pan_joint.empty()) m.fail("pan_joint", "a joint name");
  if (c.tilt_joint.empty()) m.fail("tilt_joint", "a joint name");
}

}  // namespace

const config::Section<ObserverConfig>& observer_config_schema() {
  using O = ObserverConfig;
  static const auto s =
      config::Section<O>()
          .choice("mode", &O::mode, kObserverModes,
                  "static (fixed camera: the camera section) or state (walking robot: received "
                  "per frame)")
          .number("own_robot_id", &O::own_robot_id, -1, 1000000, "",
                  "its RobotHeading stream in heading_receiver.robots is its heading too (-1 = "
                  "none)")
          .text("bind_address", &O::bind_address,
                "local address of the observer-state socket (mode state)")
          .check([](const config::Map& m, O& c) { check_address(m, "bind_address", c.bind_address); })
          .number("port", &O::port, 0, 65535, "",
                  "UDP port: JointState / RobotHeading over NimbRo, or the TWOS datagram")
          .list("senders", &O::senders, sender_schema(),
                "only these senders are accepted (port 0: any port)")
          .text("pan_joint", &O::pan_joint, "JointState name of the head pan joint")
          .text("tilt_joint", &O::tilt_joint, "JointState name of the head tilt joint")
          .check(check_joints)
          .number("log_interval_ms", &O::log_interval_ms, 0.0, 3.6e6, "ms",
                  "rate limit of warnings, per kind")
          .section("store", &O::store, heading_store_config_schema(),
                   "same tolerance as heading_store (keys and ranges as there)")
          .section("reassembly", &O::reassembly, reassembler_config_schema(),
                   "NimbRo fragment reassembly");
  return s;
}

ObserverConfig parse_observer_config(const config::Map& m) {
  return observer_config_schema().parse(m);
}

std::vector<ObserverReceiver::Sender> ObserverReceiver::make_senders(const ObserverConfig& cfg) {
  const std::vector<TopicSpec> topics = {
      {std::string(kJointStateTopic), std::string(kJointStateType), kJointStateMd5},
      {std::string(kRobotHeadingTopic), std::string(kRobotHeadingType), kRobotHeadingMd5}};
  std::vector<Sender> senders;
  for (const ObserverSenderEndpoint& s : cfg.senders) {
    boost::system::error_code ec;
    const auto a = asio::ip::make_address(s.address, ec);
    if (ec || s.port < 0 || s.port > 65535) {
      throw std::invalid_argument("net::ObserverReceiver: bad sender '" + s.address + ":" +
                                  std::to_string(s.port) + "'");
    }
    senders.push_back({normalise_address(a), static_cast<std::uint16_t>(s.port),
                       Reassembler(cfg.reassembly, topics)});
  }
  return senders;
}

ObserverReceiver::ObserverReceiver(asio::io_context& io, ObserverConfig cfg, ObserverStore& store,
                                   Clock clock)
    : cfg_(std::move(cfg)),
      store_(store),
      senders_(make_senders(cfg_)),
      c_(std::make_unique<AtomicCounters>()),
      socket_(
          io, {"net::ObserverReceiver", cfg_.bind_address, cfg_.port, 0}, std::move(clock),
          [this](std::span<const std::uint8_t> bytes, const udp::endpoint& from, TimeNs now) {
            handle(bytes, from, now);
          },
          [this](const std::string& what, TimeNs now) { on_socket_error(what, now); }) {}

ObserverReceiver::~ObserverReceiver() = default;

void ObserverReceiver::start() { socket_.start(); }

void ObserverReceiver::stop() { socket_.stop(); }

void ObserverReceiver::on_socket_error(const std::string& what, TimeNs now) {
  c_->socket_errors.fetch_add(1, std::memory_order_relaxed);
  log_limited(kLogSocket, now, what);
}

void ObserverReceiver::handle(std::span<const std::uint8_t> bytes, const udp::endpoint& from,
                              TimeNs now) {
  c_->datagrams.fetch_add(1, std::memory_order_relaxed);
  Sender* s = match_sender(senders_, from);
  const std::string who = endpoint_text(from);
  if (s == nullptr) {
    c_->unknown_sender.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogUnknown, now, "datagram from unknown sender " + who);
    return;
  }
  if (looks_like_observer_datagram(bytes)) {
    handle_observer_datagram(bytes, who, now);
    return;
  }
  CompletedMessage msg;
  const PushResult r = s->reassembler.push(bytes, now, msg);
  switch (r) {
    case PushResult::kComplete: handle_message(msg, who, now); return;
    case PushResult::kPending:
    case PushResult::kDuplicateFragment:
    case PushResult::kRepeatedCounter:
    case PushResult::kStaleCounter:
    case PushResult::kRejectedFragment:
      return;  // normal on a lossy network
    default:
      c_->bad_nimbro.fetch_add(1, std::memory_order_relaxed);
      log_limited(kLogBad, now, "sender " + who + ": dropped NimbRo datagram: " + to_string(r));
      return;
  }
}

void ObserverReceiver::handle_observer_datagram(std::span<const std::uint8_t> bytes,
                                                const std::string& who, TimeNs now) {
  ObserverDatagram d;
  const ObserverDecodeError err = decode_observer_datagram(bytes, d);
  if (err.result != ObserverDatagramResult::kOk) {
    c_->bad_observer_datagram.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogBad, now, "sender " + who + ": bad observer datagram: " + err.describe());
    return;
  }
  c_->observer_datagrams.fetch_add(1, std::memory_order_relaxed);
  ObserverValues v;
  v.pan_rad = d.head_pan_rad;
  v.tilt_rad = d.head_tilt_rad;
  add(ObserverInput::kHeadJoints, now, d.stamp_ns, v, who);
  if (d.has_trunk) {
    v.trunk_pitch_rad = d.trunk_pitch_rad;
    v.trunk_roll_rad = d.trunk_roll_rad;
    add(ObserverInput::kTrunk, now, d.stamp_ns, v, who);
  }
  if (d.has_field_pose) {
    v.field_x_m = d.field_x_m;
    v.field_y_m = d.field_y_m;
    v.field_theta_rad = d.field_theta_rad;
    v.has_field_cov = d.has_field_cov;
    v.field_cov = d.field_cov;
    add(ObserverInput::kFieldPose, now, d.stamp_ns, v, who);
  }
}

void ObserverReceiver::handle_message(const CompletedMessage& msg, const std::string& who,
                                      TimeNs now) {
  if (msg.topic == kRobotHeadingTopic) {
    RobotHeadingMsg h;
    if (const RobotHeadingResult r = deserialize(msg.payload, h); r != RobotHeadingResult::kOk) {
      c_->bad_heading.fetch_add(1, std::memory_order_relaxed);
      log_limited(kLogBad, now, "sender " + who + ": bad RobotHeading: " + to_string(r));
      return;
    }
    c_->headings.fetch_add(1, std::memory_order_relaxed);
    ObserverValues v;
    v.heading_rad = h.heading;
    add(ObserverInput::kHeading, now, stamp_ns(h), v, who);
    return;
  }
  JointStateMsg js;
  if (const JointStateResult r = deserialize(msg.payload, js); r != JointStateResult::kOk) {
    c_->bad_joint_state.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogBad, now, "sender " + who + ": bad JointState: " + to_string(r));
    return;
  }
  const auto pan = joint_position(js, cfg_.pan_joint);
  const auto tilt = joint_position(js, cfg_.tilt_joint);
  if (!pan || !tilt) {
    c_->missing_joint.fetch_add(1, std::memory_order_relaxed);
    log_limited(kLogBad, now, "sender " + who + ": JointState seq " + std::to_string(js.seq) +
                                  " lacks joint '" + (pan ? cfg_.tilt_joint : cfg_.pan_joint) +
                                  "' (observer.pan_joint / tilt_joint)");
    return;
  }
  c_->joint_states.fetch_add(1, std::memory_order_relaxed);
  ObserverValues v;
  v.pan_rad = *pan;
  v.tilt_rad = *tilt;
  add(ObserverInput::kHeadJoints, now, stamp_ns(js), v, who);
}

void ObserverReceiver::add(ObserverInput input, TimeNs now, TimeNs stamp, const ObserverValues& v,
                           const std::string& who) {
  const ObserverAddResult r = store_.add(input, now, stamp, v);
  if (r != ObserverAddResult::kNonFinite && r != ObserverAddResult::kOutOfRange) return;
  c_->rejected_values.fetch_add(1, std::memory_order_relaxed);
  log_limited(kLogBad, now, "sender " + who + ": " + to_string(input) + " rejected: " +
                                to_string(r));
}

void ObserverReceiver::log_limited(LogKind kind, TimeNs now, const std::string& what) {
  warn_limited(logs_[kind], now, static_cast<TimeNs>(cfg_.log_interval_ms * 1e6), kLogWho, what);
}

ObserverReceiverCounters ObserverReceiver::counters() const {
  const auto ld = [](const std::atomic<std::uint64_t>& a) {
    return a.load(std::memory_order_relaxed);
  };
  ObserverReceiverCounters c;
  c.datagrams = ld(c_->datagrams);
  c.unknown_sender = ld(c_->unknown_sender);
  c.socket_errors = ld(c_->socket_errors);
  c.joint_states = ld(c_->joint_states);
  c.headings = ld(c_->headings);
  c.observer_datagrams = ld(c_->observer_datagrams);
  c.bad_nimbro = ld(c_->bad_nimbro);
  c.bad_joint_state = ld(c_->bad_joint_state);
  c.missing_joint = ld(c_->missing_joint);
  c.bad_heading = ld(c_->bad_heading);
  c.bad_observer_datagram = ld(c_->bad_observer_datagram);
  c.rejected_values = ld(c_->rejected_values);
  return c;
}

}  // namespace twinsight::net
