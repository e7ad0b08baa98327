// NimbRo topic transport v1 (non-FEC) datagram codec, as sent by
// AIS-Bonn/nimbro_network's udp_sender (docs/nimbro.md, docs/nimbro.md).
//
// Wire layout, packed, little-endian, parsed by byte offsets:
//   first packet (frag_id 0), 154-byte header then <= 1290 payload bytes:
//     0 frag_id u16 | 2 msg_id u16 | 4 topic_name char[64] | 68 topic_type char[64]
//     | 132 topic_md5 u32[4] | 148 remaining_packets u16 | 150 flags u16
//     | 152 topic_msg_counter u16 | 154 payload
//   data packet (frag_id 1..n), 4-byte header then <= 1440 payload bytes:
//     0 frag_id u16 | 2 msg_id u16 | 4 payload
//   fragment n (n >= 1) holds payload bytes [1290 + (n-1)*1440, ...).
// Pure functions; thread-safe. Parsing never throws.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace twinsight::net {

constexpr std::size_t kMaxDatagramBytes = 1444;
constexpr std::size_t kFirstHeaderBytes = 154;
constexpr std::size_t kDataHeaderBytes = 4;
constexpr std::size_t kFirstMaxPayloadBytes = kMaxDatagramBytes - kFirstHeaderBytes;  // 1290
constexpr std::size_t kDataMaxPayloadBytes = kMaxDatagramBytes - kDataHeaderBytes;    // 1440
constexpr std::size_t kNameBytes = 64;  ///< topic_name / topic_type, NUL-padded.

constexpr std::uint16_t kFlagCompressed = 1U << 0;  ///< Payload is one bz2 stream.
constexpr std::uint16_t kFlagRelay = 1U << 1;       ///< Relay mode (informational for us).

using Md5Words = std::array<std::uint32_t, 4>;

enum class PacketResult : std::uint8_t {
  kOk,
  kTooShort,  ///< Shorter than its header (first: 154 B; data: 4 B + at least 1 payload byte).
  kTooLong,   ///< Longer than 1444 bytes.
  kBadName,   ///< topic_name not NUL-terminated within 64 bytes, empty, or not printable ASCII.
  kBadType,   ///< topic_type likewise.
};

const char* to_string(PacketResult r);

enum class PacketKind : std::uint8_t { kFirst, kData };

/// A parsed datagram. Views point into the datagram passed to parse_packet(), which must
/// outlive the view. Header fields of the first packet are zero for a data packet.
struct PacketView {
  PacketKind kind = PacketKind::kData;
  std::uint16_t frag_id = 0;
  std::uint16_t msg_id = 0;
  std::string_view topic_name;  ///< Without the NUL padding.
  std::string_view topic_type;
  Md5Words md5{};
  std::uint16_t remaining_packets = 0;  ///< As sent; see docs/nimbro.md before trusting it.
  std::uint16_t flags = 0;
  std::uint16_t topic_msg_counter = 0;
  std::span<const std::uint8_t> payload;
};

/// Parses one datagram. On a result other than kOk `out` is unspecified.
PacketResult parse_packet(std::span<const std::uint8_t> datagram, PacketView& out);

/// "03498d775622aafa1a40a02da1ef7cc8" -> {0x03498d77, 0x5622aafa, 0x1a40a02d, 0xa1ef7cc8}
/// (what the reference sender puts on the wire). nullopt unless exactly 32 hex digits.
std::optional<Md5Words> md5_from_hex(std::string_view hex32);
/// Inverse of md5_from_hex (lower-case).
std::string md5_to_hex(const Md5Words& md5);

/// One message to send, as the reference TopicSender sees it.
struct OutgoingMessage {
  std::string topic;   ///< e.g. "/robotmodel/robot_heading"; > 63 bytes is truncated (as the
                       ///< reference does).
  std::string type;    ///< e.g. "robotcontrol/RobotHeading"; same limit.
  Md5Words md5{};
  std::uint16_t msg_id = 0;             ///< Per-sender counter, shared by all topics.
  std::uint16_t topic_msg_counter = 0;  ///< Per-topic counter; the reference starts at 1.
  bool compress_bz2 = false;            ///< Sets flag bit 0 and bz2-compresses at block size 3.
  std::vector<std::uint8_t> payload;    ///< Uncompressed ROS1 serialisation.
};

/// The datagrams exactly as the reference sender makes them (no duplicate first packet, no
/// FEC): the first packet, then data packets 1..n in order. With compress_bz2 the bz2 stream
/// uses the reference's settings (block size 3, work factor 30) and matches its bytes; should
/// compression fail, the message goes out uncompressed with flags 0. Returns an empty vector
/// when the (compressed) payload needs more than 65535 data fragments.
std::vector<std::vector<std::uint8_t>> encode_message(const OutgoingMessage& m);

/// Little-endian helpers, exposed for the message codecs. `p` must hold enough bytes.
inline std::uint16_t load_u16_le(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t load_u32_le(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::uint64_t load_u64_le(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(load_u32_le(p)) |
         (static_cast<std::uint64_t>(load_u32_le(p + 4)) << 32);
}
inline void store_u16_le(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void store_u32_le(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void store_u64_le(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace twinsight::net
