// libFuzzer target: the fused-pose packet decoder (pose_wire.hpp, the drop-in header the
// daemon and the team's receivers share), the project's renderings of a decoded packet
// (pose_packet.hpp: to_json, to_text), the replay window and the team-key parser.
//
// Input = one datagram. Team key fixed (kKey). Checked on every input:
//   1. as received: check_framing / verify / decode / decode_and_check never crash; a forged
//      packet (the fuzzer cannot know the MAC) is refused; a packet that does decode
//      re-encodes to the same bytes (bar the reserved bytes, which decode drops);
//   2. re-signed: the same bytes with the correct MAC put in its place decode iff the framing
//      is valid, and then decode(x) re-encodes to x (reserved bytes zeroed), decode_and_check
//      accepts it once and refuses the replay, another key and a short key are refused, and
//      to_json / to_text render it;
//   3. the bytes as a sequence of sequence-number steps: ReplayWindow agrees with a plain
//      model (each number at most once, nothing 64 or more below the highest);
//   4. the bytes as a key file: parse_team_key() returns a key or throws KeyError, nothing else.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "twinsight/pose/key.hpp"
#include "twinsight/pose/pose_packet.hpp"
#include "twinsight/pose/pose_wire.hpp"

namespace {

namespace pose = twinsight::pose;

// The fixed team key of the fuzzer and of the seed packets (tests/fuzz/make_corpus.py).
constexpr std::uint8_t kKey[] = "twinsight-fuzz-team-key-32-bytes";  // 32 bytes + NUL
constexpr std::size_t kKeySize = sizeof kKey - 1;
constexpr std::uint8_t kOtherKey[] = "another-team-key-for-the-fuzzer!";
static_assert(kKeySize == 32 && sizeof kOtherKey - 1 == kKeySize);

/// Puts the correct MAC (kKey) over data[0, size - 16) into the last 16 bytes.
void sign(std::vector<std::uint8_t>& d) {
  std::uint8_t mac[32];
  FUZZ_CHECK(pose::wire_detail::hmac_sha256(kKey, kKeySize, d.data(), d.size() - pose::kMacSize,
                                            mac));
  std::memcpy(d.data() + d.size() - pose::kMacSize, mac, pose::kMacSize);
}

/// The bytes encode() writes for this (framed) packet: reserved bytes zero, MAC recomputed.
std::vector<std::uint8_t> canonical(std::vector<std::uint8_t> d) {
  d[10] = 0;  // header reserved u16
  d[11] = 0;
  const std::size_t header = pose::header_size(d[4]);
  if (d[4] == pose::kWireVersion) d[45] = 0;  // v2 reserved u8 after frame
  for (std::size_t i = 0; i < d[5]; ++i) d[header + i * pose::kRobotRecordSize + 1] = 0;
  sign(d);
  return d;
}

/// Bitwise equality through the encoder (operator== is false for NaN fields).
bool same_packet(const pose::PosePacket& a, const pose::PosePacket& b) {
  std::vector<std::uint8_t> ea;
  std::vector<std::uint8_t> eb;
  FUZZ_CHECK(pose::encode(a, kKey, kKeySize, ea) == pose::EncodeResult::kOk);
  FUZZ_CHECK(pose::encode(b, kKey, kKeySize, eb) == pose::EncodeResult::kOk);
  return ea == eb && a.version == b.version;
}

void check_decoded(const pose::PosePacket& p, const std::vector<std::uint8_t>& wire) {
  FUZZ_CHECK(p.version == pose::kWireVersion || p.version == pose::kWireVersionV1);
  FUZZ_CHECK(p.robots.size() <= pose::kMaxRobots);
  FUZZ_CHECK(wire.size() == pose::packet_size(p.robots.size(), p.version));
  std::vector<std::uint8_t> again;
  FUZZ_CHECK(pose::encode(p, kKey, kKeySize, again) == pose::EncodeResult::kOk);
  FUZZ_CHECK(again == canonical(wire));
  const std::string json = pose::to_json(p);
  FUZZ_CHECK(!json.empty() && json.front() == '{' && json.back() == '}');
  FUZZ_CHECK(json.find('\n') == std::string::npos);
  const std::string text = pose::to_text(p);
  FUZZ_CHECK(!text.empty() && text.back() == '\n');
  for (const pose::RobotPose& r : p.robots) FUZZ_CHECK(!pose::robot_state_names(r.state).empty());
  FUZZ_CHECK(!pose::packet_flag_names(p.flags).empty());
}

void check_as_received(const std::uint8_t* data, std::size_t size) {
  const pose::DecodeResult framing = pose::check_framing(data, size);
  FUZZ_CHECK(pose::to_string(framing) != nullptr);
  const pose::DecodeResult v = pose::verify(data, size, kKey, kKeySize);
  if (framing != pose::DecodeResult::kOk) FUZZ_CHECK(v == framing);
  pose::PosePacket p;
  p.team_id = 0xBEEF;  // sentinel: `out` is only written on kOk
  const pose::DecodeResult d = pose::decode(data, size, kKey, kKeySize, p);
  FUZZ_CHECK(d == v);
  pose::ReplayFilter replay;
  pose::PosePacket q;
  q.team_id = 0xBEEF;
  const pose::DecodeResult dc = pose::decode_and_check(data, size, kKey, kKeySize, replay, q);
  FUZZ_CHECK(dc == d);
  if (d != pose::DecodeResult::kOk) {
    FUZZ_CHECK(p.team_id == 0xBEEF && q.team_id == 0xBEEF);
    return;
  }
  FUZZ_CHECK(same_packet(p, q));
  check_decoded(p, std::vector<std::uint8_t>(data, data + size));
}

void check_resigned(const std::uint8_t* data, std::size_t size) {
  if (size < pose::kMinPacketSizeV1) return;
  std::vector<std::uint8_t> w(data, data + size);
  sign(w);
  const pose::DecodeResult framing = pose::check_framing(w.data(), w.size());
  pose::PosePacket p;
  const pose::DecodeResult d = pose::decode(w.data(), w.size(), kKey, kKeySize, p);
  FUZZ_CHECK(d == framing);
  if (d != pose::DecodeResult::kOk) return;
  check_decoded(p, w);

  pose::ReplayFilter replay;
  pose::PosePacket q;
  FUZZ_CHECK(pose::decode_and_check(w.data(), w.size(), kKey, kKeySize, replay, q) ==
             pose::DecodeResult::kOk);
  FUZZ_CHECK(same_packet(q, p));
  FUZZ_CHECK(pose::decode_and_check(w.data(), w.size(), kKey, kKeySize, replay, q) ==
             pose::DecodeResult::kReplayed);
  FUZZ_CHECK(replay.sender_count() == 1);
  FUZZ_CHECK(pose::decode(w.data(), w.size(), kOtherKey, kKeySize, q) ==
             pose::DecodeResult::kBadMac);
  FUZZ_CHECK(pose::decode(w.data(), w.size(), kKey, pose::kMinKeySize - 1, q) ==
             pose::DecodeResult::kBadMac);
  // Any single flipped bit is caught by the MAC (or by the framing).
  const std::size_t bit = (std::size_t{data[0]} << 8 | data[1]) % (w.size() * 8);
  w[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
  FUZZ_CHECK(pose::decode(w.data(), w.size(), kKey, kKeySize, q) != pose::DecodeResult::kOk);
}

void check_replay_window(const std::uint8_t* data, std::size_t size) {
  twinsight::fuzz::Cursor c(data, size);
  pose::ReplayWindow w;
  std::set<std::uint64_t> seen;
  std::uint64_t top = 0;
  std::uint64_t seq = c.u8() & 1 ? ~std::uint64_t{0} - 300 : 1000;  // also near the top end
  while (!c.empty()) {
    seq += static_cast<std::int8_t>(c.u8());  // steps of -128 .. 127 (wrapping is allowed)
    const bool fresh = seen.empty() || seq > top || (top - seq < 64 && seen.count(seq) == 0);
    const pose::DecodeResult r = w.check_and_update(seq);
    FUZZ_CHECK((r == pose::DecodeResult::kOk) == fresh);
    if (fresh) {
      seen.insert(seq);
      if (seq > top || seen.size() == 1) top = seq;
      FUZZ_CHECK(w.highest() == top);
    }
    FUZZ_CHECK(w.check(seq) == pose::DecodeResult::kReplayed);
  }
}

void check_key_parser(const std::uint8_t* data, std::size_t size) {
  const std::string contents(reinterpret_cast<const char*>(data), size);
  try {
    const pose::TeamKey k = pose::parse_team_key(contents, "fuzz.key");
    FUZZ_CHECK(k.size() >= pose::kMinKeySize && k.size() <= pose::kMaxKeySize);
  } catch (const pose::KeyError&) {
    // The documented error.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check_as_received(data, size);
  check_resigned(data, size);
  check_replay_window(data, size);
  check_key_parser(data, size);
  return 0;
}
