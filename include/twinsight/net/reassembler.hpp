// Reassembly of NimbRo v1 messages from ONE sender's datagrams (the receiver keeps one
// Reassembler per configured sender). Pure and single-threaded: no sockets, no clocks (the
// caller passes receive times). Thread-compatible; owned by the network thread in the daemon.
//
// Per datagram: parse -> (first packet) topic/type/md5 check against the accepted topics ->
// store the fragment under its msg_id -> once fragments 0..remaining_packets are all there,
// check the fragment sizes, concatenate, bz2-decompress if flagged (bounded), then apply the
// per-topic topic_msg_counter rule:
//   delta = (counter - last_accepted) mod 2^16 as a signed 16-bit number
//   delta > 0                     -> accept (newer)
//   delta == 0                    -> drop (repeat; the reference's rule)
//   -stale_window <= delta < 0    -> drop (older than what we already have)
//   delta < -stale_window         -> accept and restart the topic's state (sender restarted)
//   and any message after a silence of >= counter_reset_gap_ms is accepted (restart).
// So a restarted sender loses at most stale_window messages, never all of them.
// At most max_pending_messages incomplete messages are kept; the oldest is evicted. A pending
// msg_id older than counter_reset_gap_ms, or a first packet with another topic/counter under a
// pending msg_id, is taken as a reused id (sender restart, wrap): the old entry is evicted.
#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/net/nimbro_packet.hpp"

namespace twinsight::net {

struct ReassemblerConfig {
  int max_pending_messages = 32;         ///< The reference receiver's limit.
  int max_message_bytes = 1 << 20;       ///< Payload limit, compressed and uncompressed.
  int counter_stale_window = 16;         ///< Backward counter steps dropped as stale.
  double counter_reset_gap_ms = 2000.0;  ///< Silence after which any counter is accepted.
  double completed_memory_ms = 1000.0;   ///< Late fragments of completed msg_ids are dropped
                                         ///< as duplicates for this long.
};

/// Reads keys max_pending_messages, max_message_bytes, counter_stale_window,
/// counter_reset_gap_ms, completed_memory_ms; calls m.finish().
ReassemblerConfig parse_reassembler_config(const config::Map& m);
/// The `reassembly:` keys of heading_receiver and observer.
const config::Section<ReassemblerConfig>& reassembler_config_schema();

/// A topic the reassembler accepts; anything else is counted as unknown_topic (wrong name)
/// or bad_type (right name, wrong type or md5).
struct TopicSpec {
  std::string topic;
  std::string type;
  Md5Words md5{};
};

enum class PushResult : std::uint8_t {
  kPending,            ///< Stored; message not complete yet.
  kComplete,           ///< `out` holds a new message.
  kBadHeader,          ///< Datagram failed parse_packet().
  kUnknownTopic,       ///< First packet of a topic we do not accept.
  kBadType,            ///< Accepted topic name, wrong type or md5.
  kDuplicateFragment,  ///< Fragment already stored, or its message was completed recently.
  kRejectedFragment,   ///< Later fragment of a message already rejected (unknown topic etc.).
  kBadFragment,        ///< frag_id beyond remaining_packets, or fragment sizes inconsistent.
  kTooLarge,           ///< Message larger than max_message_bytes (compressed or not).
  kBadPayload,         ///< bz2 stream damaged.
  kRepeatedCounter,    ///< topic_msg_counter equal to the last accepted one.
  kStaleCounter,       ///< topic_msg_counter slightly behind the last accepted one.
};

const char* to_string(PushResult r);

struct CompletedMessage {
  std::string topic;
  std::string type;
  std::uint16_t msg_id = 0;
  std::uint16_t topic_msg_counter = 0;
  std::uint16_t flags = 0;             ///< As sent (bit 0: it was compressed).
  std::vector<std::uint8_t> payload;   ///< Uncompressed ROS1 serialisation.
  TimeNs first_recv_ns = 0;            ///< Receive time of its first datagram to arrive.
  TimeNs last_recv_ns = 0;             ///< Receive time of the completing datagram.
};

/// Counters since construction; every datagram lands in `datagrams` and in exactly one of
/// the outcome counters (pending fragments in `fragments_stored`). Evictions and counter
/// restarts are counted separately.
struct ReassemblerCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t fragments_stored = 0;
  std::uint64_t reassembled = 0;             ///< Messages completed and delivered.
  std::uint64_t bad_header = 0;
  std::uint64_t unknown_topic = 0;
  std::uint64_t bad_type = 0;
  std::uint64_t dropped_duplicate = 0;       ///< Duplicate fragments.
  std::uint64_t dropped_rejected = 0;        ///< Fragments of rejected messages.
  std::uint64_t bad_fragment = 0;
  std::uint64_t too_large = 0;
  std::uint64_t bad_payload = 0;
  std::uint64_t dropped_repeated_counter = 0;
  std::uint64_t dropped_stale_counter = 0;
  std::uint64_t dropped_incomplete_evicted = 0;  ///< Incomplete messages evicted.
  std::uint64_t counter_resets = 0;              ///< Sender restarts detected.
};

class Reassembler {
 public:
  /// `topics` empty = accept every topic (the dump tool does that). Throws std::invalid_argument
  /// on a config value out of range (start-up).
  explicit Reassembler(ReassemblerConfig cfg = {}, std::vector<TopicSpec> topics = {});

  /// Feeds one datagram received at `recv_ns` (any monotonic clock). On kComplete, `out` is
  /// overwritten with the message; otherwise `out` is left alone. Never throws except
  /// std::bad_alloc.
  PushResult push(std::span<const std::uint8_t> datagram, TimeNs recv_ns, CompletedMessage& out);

  [[nodiscard]] const ReassemblerCounters& counters() const { return counters_; }
  [[nodiscard]] std::size_t pending() const { return pending_.size(); }
  /// Forgets all pending messages and counter state (counters are kept).
  void reset();

 private:
  struct Pending {
    std::uint16_t msg_id = 0;
    bool have_first = false;
    bool rejected = false;      ///< First packet rejected: swallow the rest quietly.
    std::string topic, type;
    std::uint16_t remaining = 0;
    std::uint16_t flags = 0;
    std::uint16_t counter = 0;
    std::map<std::uint16_t, std::vector<std::uint8_t>> frags;  ///< frag_id -> payload bytes.
    std::size_t bytes = 0;
    TimeNs first_recv_ns = 0;
  };
  struct TopicState {
    bool have_last = false;
    std::uint16_t last_counter = 0;
    TimeNs last_accept_ns = 0;
  };
  struct Completed {
    std::uint16_t msg_id;
    TimeNs when_ns;
  };

  Pending* find_pending(std::uint16_t msg_id);
  Pending& new_pending(std::uint16_t msg_id, TimeNs recv_ns);
  void erase_pending(std::uint16_t msg_id);
  PushResult finish(Pending& p, TimeNs recv_ns, CompletedMessage& out);
  /// push()'s steps: the pending entry of v.msg_id unless it is of another message
  /// (evicted then), the fate of a first packet, the accepted packet stored.
  Pending* live_pending(const PacketView& v, TimeNs recv_ns);
  [[nodiscard]] PushResult judge_first(const PacketView& v, const Pending* p) const;
  PushResult reject_first(const PacketView& v, Pending* p, PushResult reject, TimeNs recv_ns);
  PushResult store(const PacketView& v, Pending* p, TimeNs recv_ns, CompletedMessage& out);
  PushResult check_counter(const std::string& topic, std::uint16_t counter, TimeNs recv_ns);
  void remember_completed(std::uint16_t msg_id, TimeNs recv_ns);
  [[nodiscard]] bool recently_completed(std::uint16_t msg_id, TimeNs recv_ns) const;

  ReassemblerConfig cfg_;
  std::vector<TopicSpec> topics_;
  std::deque<Pending> pending_;            ///< Oldest first.
  std::map<std::string, TopicState> topic_state_;
  std::deque<Completed> completed_;        ///< Oldest first, bounded by time and count.
  ReassemblerCounters counters_;
};

}  // namespace twinsight::net
