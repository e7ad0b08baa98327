#include "twinsight/net/nimbro_packet.hpp"

#include <algorithm>
#include <cstring>

#include "twinsight/net/bz2.hpp"

namespace twinsight::net {
namespace {

constexpr std::size_t kOffMsgId = 2;
constexpr std::size_t kOffTopicName = 4;
constexpr std::size_t kOffTopicType = kOffTopicName + kNameBytes;  // 68
constexpr std::size_t kOffMd5 = kOffTopicType + kNameBytes;        // 132
constexpr std::size_t kOffRemaining = kOffMd5 + 16;                // 148
constexpr std::size_t kOffFlags = kOffRemaining + 2;               // 150
constexpr std::size_t kOffCounter = kOffFlags + 2;                 // 152
static_assert(kOffCounter + 2 == kFirstHeaderBytes);

// A NUL-terminated, non-empty, printable-ASCII name inside a 64-byte field.
std::optional<std::string_view> read_name(const std::uint8_t* p) {
  const auto* end = std::find(p, p + kNameBytes, std::uint8_t{0});
  if (end == p + kNameBytes || end == p) return std::nullopt;
  for (const auto* c = p; c != end; ++c) {
    if (*c < 0x20 || *c > 0x7e) return std::nullopt;
  }
  return std::string_view(reinterpret_cast<const char*>(p), static_cast<std::size_t>(end - p));
}

void write_name(std::uint8_t* p, const std::string& s) {
  // strncpy semantics of the reference, then force the last byte to NUL.
  std::memset(p, 0, kNameBytes);
  std::memcpy(p, s.data(), std::min(s.size(), kNameBytes - 1));
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

const char* to_string(PacketResult r) {
  switch (r) {
    case PacketResult::kOk: return "ok";
    case PacketResult::kTooShort: return "too_short";
    case PacketResult::kTooLong: return "too_long";
    case PacketResult::kBadName: return "bad_name";
    case PacketResult::kBadType: return "bad_type";
  }
  return "unknown";
}

PacketResult parse_packet(std::span<const std::uint8_t> d, PacketView& out) {
  if (d.size() > kMaxDatagramBytes) return PacketResult::kTooLong;
  if (d.size() < kDataHeaderBytes) return PacketResult::kTooShort;
  out = PacketView{};
  out.frag_id = load_u16_le(d.data());
  out.msg_id = load_u16_le(d.data() + kOffMsgId);
  if (out.frag_id != 0) {
    // The sender never emits an empty data fragment.
    if (d.size() <= kDataHeaderBytes) return PacketResult::kTooShort;
    out.kind = PacketKind::kData;
    out.payload = d.subspan(kDataHeaderBytes);
    return PacketResult::kOk;
  }
  if (d.size() < kFirstHeaderBytes) return PacketResult::kTooShort;
  out.kind = PacketKind::kFirst;
  const auto name = read_name(d.data() + kOffTopicName);
  if (!name) return PacketResult::kBadName;
  const auto type = read_name(d.data() + kOffTopicType);
  if (!type) return PacketResult::kBadType;
  out.topic_name = *name;
  out.topic_type = *type;
  for (std::size_t i = 0; i < 4; ++i) out.md5[i] = load_u32_le(d.data() + kOffMd5 + 4 * i);
  out.remaining_packets = load_u16_le(d.data() + kOffRemaining);
  out.flags = load_u16_le(d.data() + kOffFlags);
  out.topic_msg_counter = load_u16_le(d.data() + kOffCounter);
  out.payload = d.subspan(kFirstHeaderBytes);
  return PacketResult::kOk;
}

std::optional<Md5Words> md5_from_hex(std::string_view hex) {
  if (hex.size() != 32) return std::nullopt;
  Md5Words w{};
  for (std::size_t i = 0; i < 32; ++i) {
    const int v = hex_digit(hex[i]);
    if (v < 0) return std::nullopt;
    w[i / 8] = (w[i / 8] << 4) | static_cast<std::uint32_t>(v);
  }
  return w;
}

std::string md5_to_hex(const Md5Words& md5) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  s.reserve(32);
  for (std::uint32_t w : md5) {
    for (int shift = 28; shift >= 0; shift -= 4) s.push_back(kDigits[(w >> shift) & 0xF]);
  }
  return s;
}

std::vector<std::vector<std::uint8_t>> encode_message(const OutgoingMessage& m) {
  std::vector<std::uint8_t> compressed;
  std::uint16_t flags = 0;
  std::span<const std::uint8_t> body(m.payload);
  if (m.compress_bz2 && bz2_compress(m.payload, compressed) == Bz2Result::kOk) {
    flags |= kFlagCompressed;
    body = compressed;
  }
  const std::size_t size = body.size();
  const std::size_t first_part = std::min(size, kFirstMaxPayloadBytes);
  const std::size_t rest = size - first_part;
  const std::size_t n_data = (rest + kDataMaxPayloadBytes - 1) / kDataMaxPayloadBytes;
  if (n_data > 65535) return {};

  std::vector<std::vector<std::uint8_t>> out;
  out.reserve(1 + n_data);
  std::vector<std::uint8_t> first(kFirstHeaderBytes + first_part);
  store_u16_le(first.data(), 0);
  store_u16_le(first.data() + kOffMsgId, m.msg_id);
  write_name(first.data() + kOffTopicName, m.topic);
  write_name(first.data() + kOffTopicType, m.type);
  for (std::size_t i = 0; i < 4; ++i) store_u32_le(first.data() + kOffMd5 + 4 * i, m.md5[i]);
  // The reference computes (size - 1290 + 1439) / 1440 in u32; that equals n_data for every
  // size below 2^32 - 149, including the wrap-around for size < 1290.
  store_u16_le(first.data() + kOffRemaining, static_cast<std::uint16_t>(n_data));
  store_u16_le(first.data() + kOffFlags, flags);
  store_u16_le(first.data() + kOffCounter, m.topic_msg_counter);
  std::copy_n(body.data(), first_part, first.data() + kFirstHeaderBytes);
  out.push_back(std::move(first));

  std::size_t offset = first_part;
  for (std::size_t frag = 1; frag <= n_data; ++frag) {
    const std::size_t part = std::min(size - offset, kDataMaxPayloadBytes);
    std::vector<std::uint8_t> dg(kDataHeaderBytes + part);
    store_u16_le(dg.data(), static_cast<std::uint16_t>(frag));
    store_u16_le(dg.data() + kOffMsgId, m.msg_id);
    std::copy_n(body.data() + offset, part, dg.data() + kDataHeaderBytes);
    offset += part;
    out.push_back(std::move(dg));
  }
  return out;
}

}  // namespace twinsight::net
