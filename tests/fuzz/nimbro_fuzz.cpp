// libFuzzer target: the NimbRo v1 datagram decoder, the Reassembler and the bz2 path.
//
// Input = a sequence of records [dt u8][len u16 LE][len bytes]: datagram `len` bytes arrives
// dt * 10 ms after the previous one (0 .. 2.55 s, so the 1 s completed-id memory and the 2 s
// counter reset gap are both crossed). Each datagram goes through parse_packet() and into two
// Reassemblers: one accepting every topic, one accepting only RobotHeading (the daemon's set).
// Checked on every input:
//   - nothing crashes, leaks or trips ASan/UBSan;
//   - parse_packet() views stay inside the datagram and agree with the byte layout;
//   - every datagram lands in exactly one outcome counter, matching the PushResult returned;
//   - pending() never exceeds max_pending_messages; payloads never exceed max_message_bytes;
//   - a completed RobotHeading message either deserialises or is rejected cleanly.
// The whole input is also parsed as one datagram and fed to bz2_decompress() (bounded). (The
// compress -> decompress round trip is in robot_heading_fuzz, through encode_message().)
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz_check.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/net/bz2.hpp"
#include "twinsight/net/nimbro_packet.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace {

using twinsight::fuzz::Cursor;
namespace net = twinsight::net;

constexpr int kMaxPending = 8;
constexpr int kMaxMessageBytes = 64 * 1024;

bool inside(std::span<const std::uint8_t> outer, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  return n == 0 || (b >= outer.data() && b + n <= outer.data() + outer.size());
}

void check_parse(std::span<const std::uint8_t> d) {
  net::PacketView v;
  const net::PacketResult r = net::parse_packet(d, v);
  FUZZ_CHECK(net::to_string(r) != nullptr);
  if (r != net::PacketResult::kOk) return;
  FUZZ_CHECK(d.size() <= net::kMaxDatagramBytes);
  FUZZ_CHECK(v.frag_id == net::load_u16_le(d.data()));
  FUZZ_CHECK(v.msg_id == net::load_u16_le(d.data() + 2));
  FUZZ_CHECK(inside(d, v.payload.data(), v.payload.size()));
  if (v.kind == net::PacketKind::kFirst) {
    FUZZ_CHECK(v.frag_id == 0);
    FUZZ_CHECK(d.size() >= net::kFirstHeaderBytes);
    FUZZ_CHECK(v.payload.size() == d.size() - net::kFirstHeaderBytes);
    FUZZ_CHECK(!v.topic_name.empty() && v.topic_name.size() < net::kNameBytes);
    FUZZ_CHECK(!v.topic_type.empty() && v.topic_type.size() < net::kNameBytes);
    FUZZ_CHECK(inside(d, v.topic_name.data(), v.topic_name.size()));
    FUZZ_CHECK(inside(d, v.topic_type.data(), v.topic_type.size()));
    FUZZ_CHECK(v.remaining_packets == net::load_u16_le(d.data() + 148));
    FUZZ_CHECK(v.flags == net::load_u16_le(d.data() + 150));
    // md5 words round-trip through the hex form.
    FUZZ_CHECK(net::md5_from_hex(net::md5_to_hex(v.md5)) == v.md5);
  } else {
    FUZZ_CHECK(v.frag_id != 0);
    FUZZ_CHECK(v.payload.size() == d.size() - net::kDataHeaderBytes);
    FUZZ_CHECK(!v.payload.empty());
  }
}

/// A Reassembler plus our own tally of what push() returned, to compare with its counters.
struct Checked {
  explicit Checked(std::vector<net::TopicSpec> topics)
      : r(make_config(), std::move(topics)) {}

  static net::ReassemblerConfig make_config() {
    net::ReassemblerConfig c;
    c.max_pending_messages = kMaxPending;
    c.max_message_bytes = kMaxMessageBytes;
    return c;
  }

  void push(std::span<const std::uint8_t> d, twinsight::TimeNs t) {
    net::CompletedMessage out;
    out.topic = "untouched";
    const net::PushResult res = r.push(d, t, out);
    FUZZ_CHECK(net::to_string(res) != nullptr);
    ++tally[static_cast<std::size_t>(res)];
    FUZZ_CHECK(r.pending() <= static_cast<std::size_t>(kMaxPending));
    if (res != net::PushResult::kComplete) {
      FUZZ_CHECK(out.topic == "untouched");  // `out` is left alone
      return;
    }
    FUZZ_CHECK(out.payload.size() <= static_cast<std::size_t>(kMaxMessageBytes));
    FUZZ_CHECK(out.first_recv_ns <= out.last_recv_ns && out.last_recv_ns == t);
    if (out.topic == net::kRobotHeadingTopic && out.type == net::kRobotHeadingType) {
      net::RobotHeadingMsg m;
      if (net::deserialize(out.payload, m) == net::RobotHeadingResult::kOk) {
        FUZZ_CHECK(net::serialize(m) == out.payload);
      }
    }
  }

  void check_counters() const {
    const net::ReassemblerCounters& c = r.counters();
    using R = net::PushResult;
    auto n = [this](R x) { return tally[static_cast<std::size_t>(x)]; };
    std::uint64_t total = 0;
    for (std::uint64_t t : tally) total += t;
    FUZZ_CHECK(c.datagrams == total);
    FUZZ_CHECK(c.fragments_stored == n(R::kPending));
    FUZZ_CHECK(c.reassembled == n(R::kComplete));
    FUZZ_CHECK(c.bad_header == n(R::kBadHeader));
    FUZZ_CHECK(c.unknown_topic == n(R::kUnknownTopic));
    FUZZ_CHECK(c.bad_type == n(R::kBadType));
    FUZZ_CHECK(c.dropped_duplicate == n(R::kDuplicateFragment));
    FUZZ_CHECK(c.dropped_rejected == n(R::kRejectedFragment));
    FUZZ_CHECK(c.bad_fragment == n(R::kBadFragment));
    FUZZ_CHECK(c.too_large == n(R::kTooLarge));
    FUZZ_CHECK(c.bad_payload == n(R::kBadPayload));
    FUZZ_CHECK(c.dropped_repeated_counter == n(R::kRepeatedCounter));
    FUZZ_CHECK(c.dropped_stale_counter == n(R::kStaleCounter));
  }

  net::Reassembler r;
  std::uint64_t tally[static_cast<std::size_t>(net::PushResult::kStaleCounter) + 1] = {};
};

void check_bz2(std::span<const std::uint8_t> in) {
  std::vector<std::uint8_t> out;
  const net::Bz2Result r = net::bz2_decompress(in, 4096, out);
  FUZZ_CHECK(net::to_string(r) != nullptr);
  FUZZ_CHECK(out.size() <= 4096 + 64 * 1024);
  if (r == net::Bz2Result::kOk) FUZZ_CHECK(out.size() <= 4096);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> whole(data, size);
  check_parse(whole);
  check_bz2(whole);

  Checked all({});
  Checked heading({{std::string(net::kRobotHeadingTopic), std::string(net::kRobotHeadingType),
                    net::kRobotHeadingMd5}});
  Cursor c(data, size);
  twinsight::TimeNs t = 1'000'000'000;
  while (!c.empty()) {
    t += twinsight::TimeNs{c.u8()} * 10'000'000;
    const std::size_t len = c.u16();
    const std::span<const std::uint8_t> d = c.bytes(len);
    check_parse(d);
    all.push(d, t);
    heading.push(d, t);
  }
  all.check_counters();
  heading.check_counters();
  return 0;
}
