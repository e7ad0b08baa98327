// The observer-state datagram for motion stacks without ROS: one small UDP datagram per
// sample with the head joints, optionally the trunk angles and the field pose from
// localization (docs/observer_state.md has the byte table). Little-endian, IEEE-754
// binary32 floats, no padding:
//   0 magic "TWOS" | 4 version u8 = 1 | 5 flags u8 | 6 length u16 (whole datagram)
//   | 8 seq u32 | 12 stamp_ns u64 (sender clock) | 20 head_pan_rad f32 | 24 head_tilt_rad f32
//   | [flags bit 0] trunk_pitch_rad f32, trunk_roll_rad f32
//   | [flags bit 1] field_x_m f32, field_y_m f32, field_theta_rad f32
//   | [flags bit 2, needs bit 1] cov_xx_m2, cov_xy_m2, cov_xtheta_m_rad, cov_yy_m2,
//                                cov_ytheta_m_rad, cov_thetatheta_rad2 (f32 each)
//   | crc32 u32: CRC-32 (IEEE 802.3, zlib's crc32) of every byte before it.
// Plain data and pure functions; thread-safe. Decoding never throws.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "twinsight/core/time.hpp"

namespace twinsight::net {

inline constexpr std::uint8_t kObserverMagic[4] = {'T', 'W', 'O', 'S'};
inline constexpr std::uint8_t kObserverDatagramVersion = 1;
inline constexpr std::size_t kObserverBaseBytes = 28;   ///< Up to and including head_tilt.
inline constexpr std::size_t kObserverTrunkBytes = 8;
inline constexpr std::size_t kObserverFieldBytes = 12;
inline constexpr std::size_t kObserverCovBytes = 24;
inline constexpr std::size_t kObserverCrcBytes = 4;
inline constexpr std::size_t kObserverMinBytes = kObserverBaseBytes + kObserverCrcBytes;  // 32
inline constexpr std::size_t kObserverMaxBytes = kObserverMinBytes + kObserverTrunkBytes +
                                                 kObserverFieldBytes + kObserverCovBytes;  // 76

enum ObserverDatagramFlags : std::uint8_t {
  kObsHasTrunk = 1U << 0,
  kObsHasFieldPose = 1U << 1,
  kObsHasFieldCov = 1U << 2,
};

/// One decoded sample. Units: radians, metres; stamp on the sender's clock.
struct ObserverDatagram {
  std::uint32_t seq = 0;
  TimeNs stamp_ns = 0;
  double head_pan_rad = 0.0;   ///< Neck yaw, > 0 turns the head left.
  double head_tilt_rad = 0.0;  ///< Head pitch, > 0 looks down.
  bool has_trunk = false;
  double trunk_pitch_rad = 0.0;  ///< > 0 leans forward.
  double trunk_roll_rad = 0.0;   ///< > 0 leans right (REP 103 roll about +x).
  bool has_field_pose = false;
  double field_x_m = 0.0, field_y_m = 0.0, field_theta_rad = 0.0;
  bool has_field_cov = false;
  /// Upper triangle of the (x, y, theta) covariance: xx, xy, xtheta, yy, ytheta, thetatheta.
  std::array<double, 6> field_cov{};
};

enum class ObserverDatagramResult : std::uint8_t {
  kOk,
  kTooShort,     ///< Fewer than 32 bytes.
  kBadMagic,     ///< Not "TWOS".
  kBadVersion,   ///< Version other than 1.
  kBadFlags,     ///< Unknown flag bits, or a covariance without a field pose.
  kBadLength,    ///< Length field or size disagree with each other or with the flags.
  kBadChecksum,  ///< CRC-32 mismatch.
  kBadValue,     ///< A value not finite or out of its range (DecodeError names it).
};

const char* to_string(ObserverDatagramResult r);

/// What went wrong, naming the field and its value (kBadValue) or the byte count (framing).
struct ObserverDecodeError {
  ObserverDatagramResult result = ObserverDatagramResult::kOk;
  const char* field = "";  ///< e.g. "head_pan_rad", "length", "crc32".
  double value = 0.0;      ///< The offending value.
  /// "bad_value: head_pan_rad = nan" and the like.
  [[nodiscard]] std::string describe() const;
};

/// Ranges checked by the decoder: angles within [-2 pi, 2 pi], field coordinates within
/// +-100 m, covariance diagonal >= 0, everything finite.
ObserverDecodeError decode_observer_datagram(std::span<const std::uint8_t> bytes,
                                             ObserverDatagram& out);
/// The datagram for `d` (its has_* flags choose the optional blocks).
std::vector<std::uint8_t> encode_observer_datagram(const ObserverDatagram& d);
/// True when the bytes start with the magic (how a receiver tells it from a NimbRo datagram).
bool looks_like_observer_datagram(std::span<const std::uint8_t> bytes);

/// CRC-32, IEEE 802.3 polynomial (reflected 0xEDB88320), init and final xor 0xFFFFFFFF.
std::uint32_t crc32_ieee(std::span<const std::uint8_t> bytes);

}  // namespace twinsight::net
