// twinsight fused-pose packet, wire format v2 (and v1): encoder, decoder, MAC check and replay
// window.
//
// DROP-IN HEADER for team members: this file is self-contained (C++17 standard library and
// OpenSSL libcrypto only; link with -lcrypto) and is the very header the twinsight daemon
// uses, so the two cannot drift apart. The byte table is in docs/pose_packet.md.
//
// Packet (all integers and floats little-endian, IEEE-754 binary32 floats):
//   header (v2: 64 bytes, v1: 44) | robot_count x 52-byte robot records | 16-byte MAC
// v2 adds to v1's header: which frame the robots are given in (egocentric only, or also the
// field frame), the status of each observer input (heading, head joints, trunk, field pose)
// and whether the camera pose is the config's static one, and the observer's field-pose
// covariance. Decoders accept both versions; the encoder writes p.version (1 or 2).
//   MAC = first 16 bytes of HMAC-SHA256(team key, every byte before the MAC).
//
// Typical receive path:
//   twinsight::pose::ReplayFilter replay;              // one per receiving socket
//   twinsight::pose::PosePacket p;
//   auto r = twinsight::pose::decode_and_check(buf, len, key.data(), key.size(), replay, p);
//   if (r == twinsight::pose::DecodeResult::kOk) use(p);
//
// Everything here is pure and thread-compatible: distinct objects may be used from distinct
// threads; one ReplayWindow/ReplayFilter must not be used from two threads at once.
#pragma once

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

namespace twinsight::pose {

// ---- constants -------------------------------------------------------------------------------

inline constexpr std::uint8_t kMagic[4] = {'T', 'W', 'S', 'P'};
inline constexpr std::uint8_t kWireVersion = 2;     ///< What the daemon sends.
inline constexpr std::uint8_t kWireVersionV1 = 1;   ///< Still decoded (and encodable).
inline constexpr std::size_t kHeaderSize = 64;       ///< v2: bytes before the first robot record.
inline constexpr std::size_t kHeaderSizeV1 = 44;     ///< v1: bytes before the first robot record.
inline constexpr std::size_t kRobotRecordSize = 52;  ///< Bytes per robot record.
inline constexpr std::size_t kMacSize = 16;          ///< Truncated HMAC-SHA256.
inline constexpr std::size_t kMaxRobots = 16;        ///< Largest packet: 892 bytes.
inline constexpr std::size_t kMinKeySize = 16;       ///< Shorter team keys are refused.
inline constexpr std::size_t kMinPacketSizeV1 = kHeaderSizeV1 + kMacSize;  ///< Smallest of all.
inline constexpr std::size_t kMinPacketSize = kHeaderSize + kMacSize;
inline constexpr std::size_t kMaxPacketSize = kMinPacketSize + kMaxRobots * kRobotRecordSize;
/// RobotPose::robot_id of a tracked robot whose identity is not (yet) known.
inline constexpr std::uint8_t kUnidentifiedRobot = 0xFF;

/// Header bytes of wire version `version` (0 for an unknown version).
constexpr std::size_t header_size(std::uint8_t version) {
  return version == kWireVersion ? kHeaderSize : version == kWireVersionV1 ? kHeaderSizeV1 : 0;
}

/// Number of bytes a packet with `robot_count` robots occupies on the wire.
constexpr std::size_t packet_size(std::size_t robot_count, std::uint8_t version = kWireVersion) {
  return header_size(version) + kMacSize + robot_count * kRobotRecordSize;
}

// ---- plain data ------------------------------------------------------------------------------

/// PosePacket::flags bits. Receivers ignore bits they do not know.
enum PacketFlags : std::uint32_t {
  kObserverPoseKnown = 1U << 0,     ///< observer_field_{x_m,y_m,heading_rad} are valid.
  kObserverHeadingKnown = 1U << 1,  ///< observer_field_heading_rad is valid (x/y maybe not).
};

/// PosePacket::frame (v2): in which frames the robots' positions are given.
enum class PoseFrame : std::uint8_t {
  kEgocentric = 0,  ///< Observer frame only (x_m, y_m): the observer's field pose is unknown.
  kField = 1,       ///< Observer frame and field frame (field_x_m, field_y_m of each robot with
                    ///< kFieldPositionValid), from the observer's fresh field pose.
};

/// The observer's inputs whose status a v2 packet carries (PosePacket::inputs).
enum class ObserverInputBit : std::uint8_t { kHeading = 0, kHeadJoints = 1, kTrunk = 2, kFieldPose = 3 };
/// Status of one input: 2 bits at 2 * ObserverInputBit in PosePacket::inputs.
enum class InputState : std::uint8_t {
  kNotUsed = 0,  ///< Not an input of this observer (a fixed camera: observer.mode static).
  kMissing = 1,  ///< Expected, never received: a fallback was used.
  kStale = 2,    ///< Received, but not fresh at the frame's time: a fallback was used.
  kFresh = 3,    ///< Fresh at the frame's time and used.
};
/// PosePacket::inputs bit 8: the camera pose was the config's static one (head joints not
/// fresh, or a fixed camera), not the kinematic chain's.
inline constexpr std::uint16_t kInputsStaticCamera = 1U << 8;

inline InputState input_state(std::uint16_t inputs, ObserverInputBit which) {
  return static_cast<InputState>((inputs >> (2 * static_cast<unsigned>(which))) & 3U);
}
inline std::uint16_t with_input_state(std::uint16_t inputs, ObserverInputBit which,
                                      InputState st) {
  const unsigned shift = 2 * static_cast<unsigned>(which);
  return static_cast<std::uint16_t>((inputs & ~(3U << shift)) |
                                    (static_cast<unsigned>(st) << shift));
}

/// RobotState bits. Receivers ignore bits they do not know.
enum RobotState : std::uint16_t {
  kVisible = 1U << 0,             ///< Seen by the camera in the frame of stamp_ns.
  kPredicted = 1U << 1,           ///< Not seen in that frame; position predicted by the filter.
  kHeadingIdentified = 1U << 2,   ///< Identity from matching seen and broadcast headings.
  kPositionOnly = 1U << 3,        ///< Identity carried by position continuity only.
  kFallen = 1U << 4,              ///< The robot appears to be lying on the ground.
  kFieldPositionValid = 1U << 5,  ///< field_x_m / field_y_m are valid.
  kHeadingValid = 1U << 6,        ///< heading_rad is valid.
  kVelocityValid = 1U << 7,       ///< vx_m_s / vy_m_s are valid.
};

/// One robot as the observer sees it. Observer frame: x forward, y left (metres, REP 103);
/// field frame: the team's common field coordinates.
struct RobotPose {
  std::uint8_t robot_id = kUnidentifiedRobot;  ///< Team-local robot id; 0xFF = unidentified.
  std::uint16_t state = 0;                     ///< RobotState bits.
  float x_m = 0.0F;                            ///< Position, observer frame.
  float y_m = 0.0F;
  float field_x_m = 0.0F;  ///< Position, field frame (valid with kFieldPositionValid).
  float field_y_m = 0.0F;
  float heading_rad = 0.0F;  ///< Absolute heading psi (field frame), (-pi, pi].
  float vx_m_s = 0.0F;       ///< Velocity, observer frame.
  float vy_m_s = 0.0F;
  float cov_xx_m2 = 0.0F;  ///< Position covariance, observer frame, m^2.
  float cov_xy_m2 = 0.0F;
  float cov_yy_m2 = 0.0F;
  float confidence = 0.0F;   ///< Identity confidence in [0, 1].
  std::uint32_t age_ms = 0;  ///< Time since the robot was last seen.

  friend bool operator==(const RobotPose& a, const RobotPose& b) {
    return a.robot_id == b.robot_id && a.state == b.state && a.x_m == b.x_m && a.y_m == b.y_m &&
           a.field_x_m == b.field_x_m && a.field_y_m == b.field_y_m &&
           a.heading_rad == b.heading_rad && a.vx_m_s == b.vx_m_s && a.vy_m_s == b.vy_m_s &&
           a.cov_xx_m2 == b.cov_xx_m2 && a.cov_xy_m2 == b.cov_xy_m2 && a.cov_yy_m2 == b.cov_yy_m2 &&
           a.confidence == b.confidence && a.age_ms == b.age_ms;
  }
  friend bool operator!=(const RobotPose& a, const RobotPose& b) { return !(a == b); }
};

/// One observer's view of its team at one instant.
struct PosePacket {
  std::uint8_t version = kWireVersion;  ///< Wire version; the encoder always writes kWireVersion.
  std::uint16_t team_id = 0;
  std::uint16_t observer_id = 0;    ///< Sender id; the replay window is per (team, observer).
  std::uint64_t seq = 0;            ///< Per-sender sequence number, strictly increasing.
  std::int64_t stamp_ns = 0;        ///< Frame time, observer's CLOCK_MONOTONIC, ns.
  std::uint32_t flags = 0;          ///< PacketFlags bits.
  float observer_field_x_m = 0.0F;  ///< Observer pose in the field frame (see flags).
  float observer_field_y_m = 0.0F;
  float observer_field_heading_rad = 0.0F;
  // v2 only (a decoded v1 packet has the defaults):
  PoseFrame frame = PoseFrame::kEgocentric;
  std::uint16_t inputs = 0;  ///< InputState per ObserverInputBit, | kInputsStaticCamera.
  float observer_cov_xx_m2 = 0.0F;  ///< Observer field-pose covariance (with kField), m^2.
  float observer_cov_xy_m2 = 0.0F;
  float observer_cov_yy_m2 = 0.0F;
  float observer_cov_theta_rad2 = 0.0F;  ///< Variance of its field heading, rad^2.
  std::vector<RobotPose> robots;  ///< At most kMaxRobots.

  friend bool operator==(const PosePacket& a, const PosePacket& b) {
    return a.version == b.version && a.team_id == b.team_id && a.observer_id == b.observer_id &&
           a.seq == b.seq && a.stamp_ns == b.stamp_ns && a.flags == b.flags &&
           a.observer_field_x_m == b.observer_field_x_m &&
           a.observer_field_y_m == b.observer_field_y_m &&
           a.observer_field_heading_rad == b.observer_field_heading_rad && a.frame == b.frame &&
           a.inputs == b.inputs && a.observer_cov_xx_m2 == b.observer_cov_xx_m2 &&
           a.observer_cov_xy_m2 == b.observer_cov_xy_m2 &&
           a.observer_cov_yy_m2 == b.observer_cov_yy_m2 &&
           a.observer_cov_theta_rad2 == b.observer_cov_theta_rad2 && a.robots == b.robots;
  }
  friend bool operator!=(const PosePacket& a, const PosePacket& b) { return !(a == b); }
};

// ---- results ---------------------------------------------------------------------------------

enum class DecodeResult : std::uint8_t {
  kOk,
  kTooShort,       ///< Fewer than kMinPacketSizeV1 bytes (or the version's header + MAC).
  kBadMagic,       ///< Not a twinsight pose packet.
  kBadVersion,     ///< Unknown wire version.
  kBadLength,      ///< Size does not match robot_count.
  kBadMac,         ///< MAC mismatch: forged, corrupted, or another key; or the key is too short.
  kReplayed,       ///< Sequence number already seen or older than the replay window.
  kTooManyRobots,  ///< robot_count > kMaxRobots.
};
inline constexpr std::size_t kDecodeResultCount = 8;

inline const char* to_string(DecodeResult r) {
  switch (r) {
    case DecodeResult::kOk:
      return "ok";
    case DecodeResult::kTooShort:
      return "too_short";
    case DecodeResult::kBadMagic:
      return "bad_magic";
    case DecodeResult::kBadVersion:
      return "bad_version";
    case DecodeResult::kBadLength:
      return "bad_length";
    case DecodeResult::kBadMac:
      return "bad_mac";
    case DecodeResult::kReplayed:
      return "replayed";
    case DecodeResult::kTooManyRobots:
      return "too_many_robots";
  }
  return "unknown";
}

enum class EncodeResult : std::uint8_t {
  kOk,
  kTooManyRobots,  ///< robots.size() > kMaxRobots; nothing written.
  kBadVersion,     ///< p.version neither 1 nor 2; nothing written.
  kKeyTooShort,    ///< key shorter than kMinKeySize; nothing written.
  kCryptoError,    ///< OpenSSL failed; nothing written.
};

inline const char* to_string(EncodeResult r) {
  switch (r) {
    case EncodeResult::kOk:
      return "ok";
    case EncodeResult::kTooManyRobots:
      return "too_many_robots";
    case EncodeResult::kBadVersion:
      return "bad_version";
    case EncodeResult::kKeyTooShort:
      return "key_too_short";
    case EncodeResult::kCryptoError:
      return "crypto_error";
  }
  return "unknown";
}

// ---- byte helpers (little-endian, independent of the host's byte order) ------------------------

namespace wire_detail {

inline void put_u8(std::uint8_t*& p, std::uint8_t v) { *p++ = v; }
inline void put_u16(std::uint8_t*& p, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u32(std::uint8_t*& p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u64(std::uint8_t*& p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_f32(std::uint8_t*& p, float v) {
  static_assert(sizeof(float) == 4, "IEEE-754 binary32 float required");
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, 4);
  put_u32(p, bits);
}

inline std::uint8_t get_u8(const std::uint8_t*& p) { return *p++; }
inline std::uint16_t get_u16(const std::uint8_t*& p) {
  std::uint16_t v = 0;
  for (int i = 0; i < 2; ++i) v = static_cast<std::uint16_t>(v | (std::uint16_t{*p++} << (8 * i)));
  return v;
}
inline std::uint32_t get_u32(const std::uint8_t*& p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t{*p++} << (8 * i);
  return v;
}
inline std::uint64_t get_u64(const std::uint8_t*& p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{*p++} << (8 * i);
  return v;
}
inline float get_f32(const std::uint8_t*& p) {
  const std::uint32_t bits = get_u32(p);
  float v = 0.0F;
  std::memcpy(&v, &bits, 4);
  return v;
}

/// Full 32-byte HMAC-SHA256 of data[0, len); false on OpenSSL failure or a short key.
inline bool hmac_sha256(const std::uint8_t* key, std::size_t key_len, const std::uint8_t* data,
                        std::size_t len, std::uint8_t (&out)[32]) {
  if (key == nullptr || key_len < kMinKeySize || key_len > 0x7fffffff) return false;
  unsigned int out_len = 0;
  const unsigned char* r =
      HMAC(EVP_sha256(), key, static_cast<int>(key_len), data, len, out, &out_len);
  return r != nullptr && out_len == 32;
}

}  // namespace wire_detail

// ---- encode ----------------------------------------------------------------------------------

/// Encodes and signs `p` into `out` (resized to packet_size(p.robots.size(), p.version)) in
/// wire version p.version (2, or 1 for receivers not yet updated: v1 drops frame, inputs and
/// the observer covariance). On any result but kOk, `out` is left empty. `key` must be at
/// least kMinKeySize bytes.
inline EncodeResult encode(const PosePacket& p, const std::uint8_t* key, std::size_t key_len,
                           std::vector<std::uint8_t>& out) {
  using namespace wire_detail;
  out.clear();
  if (p.robots.size() > kMaxRobots) return EncodeResult::kTooManyRobots;
  if (key == nullptr || key_len < kMinKeySize) return EncodeResult::kKeyTooShort;
  if (header_size(p.version) == 0) return EncodeResult::kBadVersion;
  out.resize(packet_size(p.robots.size(), p.version));
  std::uint8_t* w = out.data();
  for (std::uint8_t m : kMagic) put_u8(w, m);
  put_u8(w, p.version);
  put_u8(w, static_cast<std::uint8_t>(p.robots.size()));
  put_u16(w, p.team_id);
  put_u16(w, p.observer_id);
  put_u16(w, 0);  // reserved
  put_u32(w, p.flags);
  put_u64(w, p.seq);
  put_u64(w, static_cast<std::uint64_t>(p.stamp_ns));
  put_f32(w, p.observer_field_x_m);
  put_f32(w, p.observer_field_y_m);
  put_f32(w, p.observer_field_heading_rad);
  if (p.version == kWireVersion) {
    put_u8(w, static_cast<std::uint8_t>(p.frame));
    put_u8(w, 0);  // reserved
    put_u16(w, p.inputs);
    put_f32(w, p.observer_cov_xx_m2);
    put_f32(w, p.observer_cov_xy_m2);
    put_f32(w, p.observer_cov_yy_m2);
    put_f32(w, p.observer_cov_theta_rad2);
  }
  for (const RobotPose& r : p.robots) {
    put_u8(w, r.robot_id);
    put_u8(w, 0);  // reserved
    put_u16(w, r.state);
    put_f32(w, r.x_m);
    put_f32(w, r.y_m);
    put_f32(w, r.field_x_m);
    put_f32(w, r.field_y_m);
    put_f32(w, r.heading_rad);
    put_f32(w, r.vx_m_s);
    put_f32(w, r.vy_m_s);
    put_f32(w, r.cov_xx_m2);
    put_f32(w, r.cov_xy_m2);
    put_f32(w, r.cov_yy_m2);
    put_f32(w, r.confidence);
    put_u32(w, r.age_ms);
  }
  const std::size_t body = out.size() - kMacSize;
  std::uint8_t mac[32];
  if (!hmac_sha256(key, key_len, out.data(), body, mac)) {
    out.clear();
    return EncodeResult::kCryptoError;
  }
  std::memcpy(out.data() + body, mac, kMacSize);
  OPENSSL_cleanse(mac, sizeof mac);
  return EncodeResult::kOk;
}

inline EncodeResult encode(const PosePacket& p, const std::vector<std::uint8_t>& key,
                           std::vector<std::uint8_t>& out) {
  return encode(p, key.data(), key.size(), out);
}

// ---- verify and decode -----------------------------------------------------------------------

/// Checks framing (size, magic, version, robot count, length) without the key. Cheap; run it
/// before verify() to drop junk without computing a MAC.
inline DecodeResult check_framing(const std::uint8_t* data, std::size_t len) {
  if (data == nullptr || len < kMinPacketSizeV1) return DecodeResult::kTooShort;
  if (std::memcmp(data, kMagic, sizeof kMagic) != 0) return DecodeResult::kBadMagic;
  const std::uint8_t version = data[4];
  if (header_size(version) == 0) return DecodeResult::kBadVersion;
  if (len < packet_size(0, version)) return DecodeResult::kTooShort;
  const std::size_t count = data[5];
  if (count > kMaxRobots) return DecodeResult::kTooManyRobots;
  if (len != packet_size(count, version)) return DecodeResult::kBadLength;
  return DecodeResult::kOk;
}

/// check_framing(), then the MAC in constant time. No replay check.
inline DecodeResult verify(const std::uint8_t* data, std::size_t len, const std::uint8_t* key,
                           std::size_t key_len) {
  const DecodeResult framing = check_framing(data, len);
  if (framing != DecodeResult::kOk) return framing;
  std::uint8_t mac[32];
  if (!wire_detail::hmac_sha256(key, key_len, data, len - kMacSize, mac)) {
    return DecodeResult::kBadMac;
  }
  const bool same = CRYPTO_memcmp(mac, data + len - kMacSize, kMacSize) == 0;
  OPENSSL_cleanse(mac, sizeof mac);
  return same ? DecodeResult::kOk : DecodeResult::kBadMac;
}

/// verify(), then parses into `out` (only written on kOk). No replay check: see
/// decode_and_check().
inline DecodeResult decode(const std::uint8_t* data, std::size_t len, const std::uint8_t* key,
                           std::size_t key_len, PosePacket& out) {
  using namespace wire_detail;
  const DecodeResult v = verify(data, len, key, key_len);
  if (v != DecodeResult::kOk) return v;
  const std::uint8_t* r = data + 4;
  PosePacket p;
  p.version = get_u8(r);
  const std::size_t count = get_u8(r);
  p.team_id = get_u16(r);
  p.observer_id = get_u16(r);
  (void)get_u16(r);  // reserved
  p.flags = get_u32(r);
  p.seq = get_u64(r);
  p.stamp_ns = static_cast<std::int64_t>(get_u64(r));
  p.observer_field_x_m = get_f32(r);
  p.observer_field_y_m = get_f32(r);
  p.observer_field_heading_rad = get_f32(r);
  if (p.version == kWireVersion) {
    p.frame = static_cast<PoseFrame>(get_u8(r));  // unknown values are kept as sent
    (void)get_u8(r);                              // reserved
    p.inputs = get_u16(r);
    p.observer_cov_xx_m2 = get_f32(r);
    p.observer_cov_xy_m2 = get_f32(r);
    p.observer_cov_yy_m2 = get_f32(r);
    p.observer_cov_theta_rad2 = get_f32(r);
  }
  p.robots.resize(count);
  for (RobotPose& rp : p.robots) {
    rp.robot_id = get_u8(r);
    (void)get_u8(r);  // reserved
    rp.state = get_u16(r);
    rp.x_m = get_f32(r);
    rp.y_m = get_f32(r);
    rp.field_x_m = get_f32(r);
    rp.field_y_m = get_f32(r);
    rp.heading_rad = get_f32(r);
    rp.vx_m_s = get_f32(r);
    rp.vy_m_s = get_f32(r);
    rp.cov_xx_m2 = get_f32(r);
    rp.cov_xy_m2 = get_f32(r);
    rp.cov_yy_m2 = get_f32(r);
    rp.confidence = get_f32(r);
    rp.age_ms = get_u32(r);
  }
  out = std::move(p);
  return DecodeResult::kOk;
}

inline DecodeResult decode(const std::uint8_t* data, std::size_t len,
                           const std::vector<std::uint8_t>& key, PosePacket& out) {
  return decode(data, len, key.data(), key.size(), out);
}

// ---- replay protection -----------------------------------------------------------------------

/// Sliding 64-packet anti-replay window for one sender (as IPsec/DTLS): accepts each sequence
/// number at most once, and only if it is newer than (highest seen - 64). Packets reordered
/// within the window are accepted once. Thread-compatible.
class ReplayWindow {
 public:
  static constexpr std::uint64_t kWindowSize = 64;

  /// kOk if `seq` would be accepted now; kReplayed otherwise. Does not change the window.
  DecodeResult check(std::uint64_t seq) const {
    if (!any_ || seq > top_) return DecodeResult::kOk;
    const std::uint64_t behind = top_ - seq;
    if (behind >= kWindowSize) return DecodeResult::kReplayed;
    return ((bits_ >> behind) & 1U) != 0 ? DecodeResult::kReplayed : DecodeResult::kOk;
  }

  /// Marks `seq` as seen. Call only for authenticated packets that passed check().
  void update(std::uint64_t seq) {
    if (!any_) {
      any_ = true;
      top_ = seq;
      bits_ = 1;
      return;
    }
    if (seq > top_) {
      const std::uint64_t shift = seq - top_;
      bits_ = shift >= kWindowSize ? 0 : bits_ << shift;
      bits_ |= 1;
      top_ = seq;
      return;
    }
    const std::uint64_t behind = top_ - seq;
    if (behind < kWindowSize) bits_ |= std::uint64_t{1} << behind;
  }

  /// check(), and update() on kOk.
  DecodeResult check_and_update(std::uint64_t seq) {
    const DecodeResult r = check(seq);
    if (r == DecodeResult::kOk) update(seq);
    return r;
  }

  [[nodiscard]] std::uint64_t highest() const { return top_; }
  [[nodiscard]] bool empty() const { return !any_; }

 private:
  bool any_ = false;
  std::uint64_t top_ = 0;   ///< Highest sequence number accepted.
  std::uint64_t bits_ = 0;  ///< Bit i set: top_ - i was accepted.
};

/// One ReplayWindow per (team_id, observer_id). Windows are created only for authenticated
/// packets, so only key holders can add entries. Thread-compatible.
class ReplayFilter {
 public:
  DecodeResult check_and_update(std::uint16_t team_id, std::uint16_t observer_id,
                                std::uint64_t seq) {
    return windows_[(std::uint32_t{team_id} << 16) | observer_id].check_and_update(seq);
  }
  [[nodiscard]] std::size_t sender_count() const { return windows_.size(); }

 private:
  std::map<std::uint32_t, ReplayWindow> windows_;
};

/// The whole receive path: decode() (framing + MAC), then the replay window of the packet's
/// (team, observer). `out` is only written on kOk.
inline DecodeResult decode_and_check(const std::uint8_t* data, std::size_t len,
                                     const std::uint8_t* key, std::size_t key_len,
                                     ReplayFilter& replay, PosePacket& out) {
  PosePacket p;
  const DecodeResult d = decode(data, len, key, key_len, p);
  if (d != DecodeResult::kOk) return d;
  const DecodeResult r = replay.check_and_update(p.team_id, p.observer_id, p.seq);
  if (r != DecodeResult::kOk) return r;
  out = std::move(p);
  return DecodeResult::kOk;
}

}  // namespace twinsight::pose
