#include "twinsight/net/observer_datagram.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "twinsight/core/angle.hpp"
#include "twinsight/net/nimbro_packet.hpp"

namespace twinsight::net {
namespace {

constexpr double kMaxFieldM = 100.0;

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

std::size_t expected_size(std::uint8_t flags) {
  std::size_t n = kObserverMinBytes;
  if (flags & kObsHasTrunk) n += kObserverTrunkBytes;
  if (flags & kObsHasFieldPose) n += kObserverFieldBytes;
  if (flags & kObsHasFieldCov) n += kObserverCovBytes;
  return n;
}

float get_f32(const std::uint8_t*& p) {
  const float v = std::bit_cast<float>(load_u32_le(p));
  p += 4;
  return v;
}
void put_f32(std::vector<std::uint8_t>& b, double v) {
  const std::size_t at = b.size();
  b.resize(at + 4);
  store_u32_le(b.data() + at, std::bit_cast<std::uint32_t>(static_cast<float>(v)));
}

ObserverDecodeError bad(ObserverDatagramResult r, const char* field, double value) {
  return {r, field, value};
}

/// Reads one f32 into `out`, checking it is finite and within [lo, hi].
bool read_checked(const std::uint8_t*& p, const char* field, double lo, double hi, double& out,
                  ObserverDecodeError& err) {
  const double v = get_f32(p);
  if (!std::isfinite(v) || v < lo || v > hi) {
    err = bad(ObserverDatagramResult::kBadValue, field, v);
    return false;
  }
  out = v;
  return true;
}

ObserverDecodeError check_framing(std::span<const std::uint8_t> b) {
  using R = ObserverDatagramResult;
  if (b.size() < kObserverMinBytes) return bad(R::kTooShort, "size", static_cast<double>(b.size()));
  if (std::memcmp(b.data(), kObserverMagic, 4) != 0) return bad(R::kBadMagic, "magic", 0.0);
  if (b[4] != kObserverDatagramVersion) return bad(R::kBadVersion, "version", b[4]);
  const std::uint8_t flags = b[5];
  if ((flags & ~(kObsHasTrunk | kObsHasFieldPose | kObsHasFieldCov)) != 0 ||
      ((flags & kObsHasFieldCov) && !(flags & kObsHasFieldPose))) {
    return bad(R::kBadFlags, "flags", flags);
  }
  const std::size_t length = load_u16_le(b.data() + 6);
  if (length != b.size()) return bad(R::kBadLength, "length", static_cast<double>(length));
  if (length != expected_size(flags)) return bad(R::kBadLength, "length", static_cast<double>(length));
  const std::uint32_t crc = load_u32_le(b.data() + b.size() - kObserverCrcBytes);
  if (crc != crc32_ieee(b.first(b.size() - kObserverCrcBytes))) {
    return bad(R::kBadChecksum, "crc32", crc);
  }
  return {};
}

bool read_field_block(const std::uint8_t*& p, bool with_cov, ObserverDatagram& d,
                      ObserverDecodeError& err) {
  d.has_field_pose = true;
  if (!read_checked(p, "field_x_m", -kMaxFieldM, kMaxFieldM, d.field_x_m, err) ||
      !read_checked(p, "field_y_m", -kMaxFieldM, kMaxFieldM, d.field_y_m, err) ||
      !read_checked(p, "field_theta_rad", -kTwoPi, kTwoPi, d.field_theta_rad, err)) {
    return false;
  }
  if (!with_cov) return true;
  d.has_field_cov = true;
  static constexpr const char* kNames[6] = {"cov_xx_m2",        "cov_xy_m2",
                                            "cov_xtheta_m_rad", "cov_yy_m2",
                                            "cov_ytheta_m_rad", "cov_thetatheta_rad2"};
  for (int i = 0; i < 6; ++i) {
    const bool diagonal = i == 0 || i == 3 || i == 5;
    if (!read_checked(p, kNames[i], diagonal ? 0.0 : -1e6, 1e6, d.field_cov[i], err)) return false;
  }
  return true;
}

}  // namespace

const char* to_string(ObserverDatagramResult r) {
  switch (r) {
    case ObserverDatagramResult::kOk: return "ok";
    case ObserverDatagramResult::kTooShort: return "too_short";
    case ObserverDatagramResult::kBadMagic: return "bad_magic";
    case ObserverDatagramResult::kBadVersion: return "bad_version";
    case ObserverDatagramResult::kBadFlags: return "bad_flags";
    case ObserverDatagramResult::kBadLength: return "bad_length";
    case ObserverDatagramResult::kBadChecksum: return "bad_checksum";
    case ObserverDatagramResult::kBadValue: return "bad_value";
  }
  return "unknown";
}

std::string ObserverDecodeError::describe() const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s: %s = %g", to_string(result), field, value);
  return buf;
}

std::uint32_t crc32_ieee(std::span<const std::uint8_t> bytes) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::uint8_t b : bytes) c = table[(c ^ b) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

bool looks_like_observer_datagram(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), kObserverMagic, 4) == 0;
}

ObserverDecodeError decode_observer_datagram(std::span<const std::uint8_t> b,
                                             ObserverDatagram& out) {
  ObserverDecodeError err = check_framing(b);
  if (err.result != ObserverDatagramResult::kOk) return err;
  const std::uint8_t flags = b[5];
  ObserverDatagram d;
  d.seq = load_u32_le(b.data() + 8);
  d.stamp_ns = static_cast<TimeNs>(load_u64_le(b.data() + 12));
  if (d.stamp_ns < 0) return bad(ObserverDatagramResult::kBadValue, "stamp_ns", static_cast<double>(d.stamp_ns));
  const std::uint8_t* p = b.data() + 20;
  if (!read_checked(p, "head_pan_rad", -kTwoPi, kTwoPi, d.head_pan_rad, err) ||
      !read_checked(p, "head_tilt_rad", -kTwoPi, kTwoPi, d.head_tilt_rad, err)) {
    return err;
  }
  if (flags & kObsHasTrunk) {
    d.has_trunk = true;
    if (!read_checked(p, "trunk_pitch_rad", -kTwoPi, kTwoPi, d.trunk_pitch_rad, err) ||
        !read_checked(p, "trunk_roll_rad", -kTwoPi, kTwoPi, d.trunk_roll_rad, err)) {
      return err;
    }
  }
  if ((flags & kObsHasFieldPose) &&
      !read_field_block(p, (flags & kObsHasFieldCov) != 0, d, err)) {
    return err;
  }
  out = d;
  return {};
}

std::vector<std::uint8_t> encode_observer_datagram(const ObserverDatagram& d) {
  std::uint8_t flags = 0;
  if (d.has_trunk) flags |= kObsHasTrunk;
  if (d.has_field_pose) flags |= kObsHasFieldPose;
  if (d.has_field_pose && d.has_field_cov) flags |= kObsHasFieldCov;
  std::vector<std::uint8_t> b(20);
  std::memcpy(b.data(), kObserverMagic, 4);
  b[4] = kObserverDatagramVersion;
  b[5] = flags;
  store_u16_le(b.data() + 6, static_cast<std::uint16_t>(expected_size(flags)));
  store_u32_le(b.data() + 8, d.seq);
  store_u64_le(b.data() + 12, static_cast<std::uint64_t>(d.stamp_ns));
  put_f32(b, d.head_pan_rad);
  put_f32(b, d.head_tilt_rad);
  if (flags & kObsHasTrunk) {
    put_f32(b, d.trunk_pitch_rad);
    put_f32(b, d.trunk_roll_rad);
  }
  if (flags & kObsHasFieldPose) {
    put_f32(b, d.field_x_m);
    put_f32(b, d.field_y_m);
    put_f32(b, d.field_theta_rad);
  }
  if (flags & kObsHasFieldCov) {
    for (double c : d.field_cov) put_f32(b, c);
  }
  const std::uint32_t crc = crc32_ieee(b);
  b.resize(b.size() + 4);
  store_u32_le(b.data() + b.size() - 4, crc);
  return b;
}

}  // namespace twinsight::net
