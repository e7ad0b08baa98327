#include "twinsight/net/reassembler.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "twinsight/net/bz2.hpp"

namespace twinsight::net {
namespace {

constexpr std::size_t kMaxCompletedMemory = 1024;

TimeNs ms_to_ns(double ms) { return static_cast<TimeNs>(ms * 1e6); }

}  // namespace

const char* to_string(PushResult r) {
  switch (r) {
    case PushResult::kPending: return "pending";
    case PushResult::kComplete: return "complete";
    case PushResult::kBadHeader: return "bad_header";
    case PushResult::kUnknownTopic: return "unknown_topic";
    case PushResult::kBadType: return "bad_type";
    case PushResult::kDuplicateFragment: return "duplicate_fragment";
    case PushResult::kRejectedFragment: return "rejected_fragment";
    case PushResult::kBadFragment: return "bad_fragment";
    case PushResult::kTooLarge: return "too_large";
    case PushResult::kBadPayload: return "bad_payload";
    case PushResult::kRepeatedCounter: return "repeated_counter";
    case PushResult::kStaleCounter: return "stale_counter";
  }
  return "unknown";
}

const config::Section<ReassemblerConfig>& reassembler_config_schema() {
  using R = ReassemblerConfig;
  static const auto s =
      config::Section<R>()
          .number("max_pending_messages", &R::max_pending_messages, 1, 4096, "messages",
                  "messages being reassembled at once")
          .number("max_message_bytes", &R::max_message_bytes, 48, 64 << 20, "bytes",
                  "payload limit, compressed and uncompressed")
          .number("counter_stale_window", &R::counter_stale_window, 0, 32767, "",
                  "backward counter steps dropped as stale")
          .number("counter_reset_gap_ms", &R::counter_reset_gap_ms, 0.0, 3.6e6, "ms",
                  "silence after which any counter is accepted")
          .number("completed_memory_ms", &R::completed_memory_ms, 0.0, 60000.0, "ms",
                  "late fragments of completed messages are dropped as duplicates this long");
  return s;
}

ReassemblerConfig parse_reassembler_config(const config::Map& m) {
  return reassembler_config_schema().parse(m);
}

Reassembler::Reassembler(ReassemblerConfig cfg, std::vector<TopicSpec> topics)
    : cfg_(cfg), topics_(std::move(topics)) {
  if (cfg_.max_pending_messages < 1 || cfg_.max_message_bytes < 1 ||
      cfg_.counter_stale_window < 0 || cfg_.counter_stale_window > 32767 ||
      !(cfg_.counter_reset_gap_ms >= 0.0) || !(cfg_.completed_memory_ms >= 0.0)) {
    throw std::invalid_argument("net::Reassembler: config value out of range");
  }
}

void Reassembler::reset() {
  pending_.clear();
  topic_state_.clear();
  completed_.clear();
}

Reassembler::Pending* Reassembler::find_pending(std::uint16_t msg_id) {
  for (auto& p : pending_) {
    if (p.msg_id == msg_id) return &p;
  }
  return nullptr;
}

Reassembler::Pending& Reassembler::new_pending(std::uint16_t msg_id, TimeNs recv_ns) {
  while (pending_.size() >= static_cast<std::size_t>(cfg_.max_pending_messages)) {
    if (!pending_.front().rejected) ++counters_.dropped_incomplete_evicted;
    pending_.pop_front();
  }
  Pending p;
  p.msg_id = msg_id;
  p.first_recv_ns = recv_ns;
  pending_.push_back(std::move(p));
  return pending_.back();
}

void Reassembler::erase_pending(std::uint16_t msg_id) {
  const auto it = std::find_if(pending_.begin(), pending_.end(),
                               [msg_id](const Pending& p) { return p.msg_id == msg_id; });
  if (it != pending_.end()) pending_.erase(it);
}

void Reassembler::remember_completed(std::uint16_t msg_id, TimeNs recv_ns) {
  completed_.push_back({msg_id, recv_ns});
  while (completed_.size() > kMaxCompletedMemory) completed_.pop_front();
}

bool Reassembler::recently_completed(std::uint16_t msg_id, TimeNs recv_ns) const {
  const TimeNs horizon = ms_to_ns(cfg_.completed_memory_ms);
  for (auto it = completed_.rbegin(); it != completed_.rend(); ++it) {
    if (recv_ns - it->when_ns > horizon) break;  // older entries are older still
    if (it->msg_id == msg_id) return true;
  }
  return false;
}

PushResult Reassembler::push(std::span<const std::uint8_t> datagram, TimeNs recv_ns,
                             CompletedMessage& out) {
  ++counters_.datagrams;
  // Forget completed ids beyond the memory horizon.
  const TimeNs horizon = ms_to_ns(cfg_.completed_memory_ms);
  while (!completed_.empty() && recv_ns - completed_.front().when_ns > horizon) {
    completed_.pop_front();
  }

  PacketView v;
  if (parse_packet(datagram, v) != PacketResult::kOk) {
    ++counters_.bad_header;
    return PushResult::kBadHeader;
  }
  if (recently_completed(v.msg_id, recv_ns)) {
    ++counters_.dropped_duplicate;
    return PushResult::kDuplicateFragment;
  }
  const std::size_t max_bytes = static_cast<std::size_t>(cfg_.max_message_bytes);
  // Smallest payload a message with this fragment can have.
  if (v.frag_id > 0 &&
      kFirstMaxPayloadBytes + (std::size_t{v.frag_id} - 1) * kDataMaxPayloadBytes + 1 >
          max_bytes) {
    ++counters_.too_large;
    return PushResult::kTooLarge;
  }

  Pending* p = live_pending(v, recv_ns);
  if (p != nullptr && p->rejected) {
    ++counters_.dropped_rejected;
    return PushResult::kRejectedFragment;
  }
  if (p != nullptr && p->frags.count(v.frag_id) != 0) {
    ++counters_.dropped_duplicate;
    return PushResult::kDuplicateFragment;
  }

  if (v.kind == PacketKind::kFirst) {
    const PushResult reject = judge_first(v, p);
    if (reject != PushResult::kPending) return reject_first(v, p, reject, recv_ns);
    if (p == nullptr) p = &new_pending(v.msg_id, recv_ns);
    p->have_first = true;
    p->topic.assign(v.topic_name);
    p->type.assign(v.topic_type);
    p->remaining = v.remaining_packets;
    p->flags = v.flags;
    p->counter = v.topic_msg_counter;
  } else {
    if (p != nullptr && p->have_first && v.frag_id > p->remaining) {
      ++counters_.bad_fragment;
      return PushResult::kBadFragment;
    }
    if (p == nullptr) p = &new_pending(v.msg_id, recv_ns);
  }
  return store(v, p, recv_ns, out);
}

Reassembler::Pending* Reassembler::live_pending(const PacketView& v, TimeNs recv_ns) {
  Pending* p = find_pending(v.msg_id);
  if (p != nullptr && recv_ns - p->first_recv_ns > ms_to_ns(cfg_.counter_reset_gap_ms)) {
    // An id this old is a different message (the sender restarted or msg_id wrapped).
    if (!p->rejected) ++counters_.dropped_incomplete_evicted;
    erase_pending(v.msg_id);
    p = nullptr;
  }
  if (p != nullptr && v.kind == PacketKind::kFirst && p->have_first &&
      (p->topic != v.topic_name || p->counter != v.topic_msg_counter)) {
    // A different message under the same msg_id (sender restart, wrap): start over.
    if (!p->rejected) ++counters_.dropped_incomplete_evicted;
    erase_pending(v.msg_id);
    p = nullptr;
  }
  return p;
}

PushResult Reassembler::judge_first(const PacketView& v, const Pending* p) const {
  const std::size_t max_bytes = static_cast<std::size_t>(cfg_.max_message_bytes);
  PushResult reject = PushResult::kPending;
  if (!topics_.empty()) {
    const auto it = std::find_if(topics_.begin(), topics_.end(), [&v](const TopicSpec& t) {
      return t.topic == v.topic_name;
    });
    if (it == topics_.end()) {
      reject = PushResult::kUnknownTopic;
    } else if (it->type != v.topic_type || it->md5 != v.md5) {
      reject = PushResult::kBadType;
    }
  }
  if (reject == PushResult::kPending && v.remaining_packets > 0 &&
      kFirstMaxPayloadBytes + (std::size_t{v.remaining_packets} - 1) * kDataMaxPayloadBytes + 1 >
          max_bytes) {
    reject = PushResult::kTooLarge;
  }
  if (reject == PushResult::kPending && p != nullptr &&
      p->frags.rbegin()->first > v.remaining_packets) {
    reject = PushResult::kBadFragment;  // earlier fragments contradict remaining_packets
  }
  return reject;
}

PushResult Reassembler::reject_first(const PacketView& v, Pending* p, PushResult reject,
                                     TimeNs recv_ns) {
  switch (reject) {
    case PushResult::kUnknownTopic: ++counters_.unknown_topic; break;
    case PushResult::kBadType: ++counters_.bad_type; break;
    case PushResult::kTooLarge: ++counters_.too_large; break;
    default: ++counters_.bad_fragment; break;
  }
  if (v.remaining_packets == 0 && p == nullptr) return reject;  // nothing more will come
  if (p == nullptr) p = &new_pending(v.msg_id, recv_ns);
  p->rejected = true;
  p->have_first = true;
  p->topic.assign(v.topic_name);
  p->counter = v.topic_msg_counter;
  p->frags.clear();
  p->bytes = 0;
  return reject;
}

PushResult Reassembler::store(const PacketView& v, Pending* p, TimeNs recv_ns,
                              CompletedMessage& out) {
  p->frags.emplace(v.frag_id, std::vector<std::uint8_t>(v.payload.begin(), v.payload.end()));
  p->bytes += v.payload.size();
  if (!p->have_first || p->frags.size() != std::size_t{p->remaining} + 1) {
    ++counters_.fragments_stored;
    return PushResult::kPending;
  }
  Pending done = std::move(*p);
  erase_pending(done.msg_id);
  return finish(done, recv_ns, out);
}

PushResult Reassembler::finish(Pending& p, TimeNs recv_ns, CompletedMessage& out) {
  // Every fragment but the last must be full; the last must not be empty (or be frag 0).
  for (const auto& [id, bytes] : p.frags) {
    const bool last = id == p.remaining;
    const std::size_t full = id == 0 ? kFirstMaxPayloadBytes : kDataMaxPayloadBytes;
    if ((!last && bytes.size() != full) || (last && id != 0 && bytes.empty())) {
      ++counters_.bad_fragment;
      return PushResult::kBadFragment;
    }
  }
  remember_completed(p.msg_id, recv_ns);
  std::vector<std::uint8_t> body;
  body.reserve(p.bytes);
  for (const auto& [id, bytes] : p.frags) body.insert(body.end(), bytes.begin(), bytes.end());
  if (body.size() > static_cast<std::size_t>(cfg_.max_message_bytes)) {
    ++counters_.too_large;
    return PushResult::kTooLarge;
  }
  std::vector<std::uint8_t> payload;
  if ((p.flags & kFlagCompressed) != 0) {
    const Bz2Result r =
        bz2_decompress(body, static_cast<std::size_t>(cfg_.max_message_bytes), payload);
    if (r == Bz2Result::kTooLarge) {
      ++counters_.too_large;
      return PushResult::kTooLarge;
    }
    if (r != Bz2Result::kOk) {
      ++counters_.bad_payload;
      return PushResult::kBadPayload;
    }
  } else {
    payload = std::move(body);
  }
  const PushResult c = check_counter(p.topic, p.counter, recv_ns);
  if (c != PushResult::kComplete) return c;
  ++counters_.reassembled;
  out.topic = std::move(p.topic);
  out.type = std::move(p.type);
  out.msg_id = p.msg_id;
  out.topic_msg_counter = p.counter;
  out.flags = p.flags;
  out.payload = std::move(payload);
  out.first_recv_ns = p.first_recv_ns;
  out.last_recv_ns = recv_ns;
  return PushResult::kComplete;
}

PushResult Reassembler::check_counter(const std::string& topic, std::uint16_t counter,
                                      TimeNs recv_ns) {
  TopicState& s = topic_state_[topic];
  if (s.have_last) {
    const auto delta =
        static_cast<std::int16_t>(static_cast<std::uint16_t>(counter - s.last_counter));
    const bool long_gap = recv_ns - s.last_accept_ns >= ms_to_ns(cfg_.counter_reset_gap_ms);
    if (long_gap) {
      if (delta <= 0) ++counters_.counter_resets;  // silence, then an old counter: restarted
    } else if (delta == 0) {
      ++counters_.dropped_repeated_counter;
      return PushResult::kRepeatedCounter;
    } else if (delta < 0 && delta >= -cfg_.counter_stale_window) {
      ++counters_.dropped_stale_counter;
      return PushResult::kStaleCounter;
    } else if (delta < 0) {
      ++counters_.counter_resets;  // far backwards: the sender restarted
    }
  }
  s.have_last = true;
  s.last_counter = counter;
  s.last_accept_ns = recv_ns;
  return PushResult::kComplete;
}

}  // namespace twinsight::net
