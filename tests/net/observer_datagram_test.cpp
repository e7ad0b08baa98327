#include "twinsight/net/observer_datagram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "twinsight/net/nimbro_packet.hpp"

namespace twinsight::net {
namespace {

ObserverDatagram full_sample() {
  ObserverDatagram d;
  d.seq = 7;
  d.stamp_ns = 1'700'000'000'123'456'789;
  d.head_pan_rad = 0.5;
  d.head_tilt_rad = 0.25;
  d.has_trunk = true;
  d.trunk_pitch_rad = 0.125;
  d.trunk_roll_rad = -0.0625;
  d.has_field_pose = true;
  d.field_x_m = -1.5;
  d.field_y_m = 2.25;
  d.field_theta_rad = 3.0;
  d.has_field_cov = true;
  d.field_cov = {0.01, 0.0, 0.0, 0.02, 0.0, 0.005};
  return d;
}

void expect_same(const ObserverDatagram& a, const ObserverDatagram& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_FLOAT_EQ(a.head_pan_rad, b.head_pan_rad);
  EXPECT_FLOAT_EQ(a.head_tilt_rad, b.head_tilt_rad);
  EXPECT_EQ(a.has_trunk, b.has_trunk);
  EXPECT_FLOAT_EQ(a.trunk_pitch_rad, b.trunk_pitch_rad);
  EXPECT_FLOAT_EQ(a.trunk_roll_rad, b.trunk_roll_rad);
  EXPECT_EQ(a.has_field_pose, b.has_field_pose);
  EXPECT_FLOAT_EQ(a.field_x_m, b.field_x_m);
  EXPECT_FLOAT_EQ(a.field_y_m, b.field_y_m);
  EXPECT_FLOAT_EQ(a.field_theta_rad, b.field_theta_rad);
  EXPECT_EQ(a.has_field_cov, b.has_field_cov);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(a.field_cov[i], b.field_cov[i]);
}

TEST(ObserverDatagram, Crc32IsZlibs) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32_ieee({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}),
            0xCBF43926U);  // the standard check value
}

TEST(ObserverDatagram, SizesFollowTheFlags) {
  ObserverDatagram d;
  EXPECT_EQ(encode_observer_datagram(d).size(), kObserverMinBytes);
  d.has_trunk = true;
  EXPECT_EQ(encode_observer_datagram(d).size(), 40U);
  d.has_field_pose = true;
  EXPECT_EQ(encode_observer_datagram(d).size(), 52U);
  d.has_field_cov = true;
  EXPECT_EQ(encode_observer_datagram(d).size(), kObserverMaxBytes);
  EXPECT_EQ(kObserverMaxBytes, 76U);
}

// Bytes written by hand from the table in docs/observer_state.md (head only, stamp 1 s).
TEST(ObserverDatagram, MatchesTheDocumentedExample) {
  ObserverDatagram d;
  d.seq = 1;
  d.stamp_ns = 1'000'000'000;
  d.head_pan_rad = 0.5;
  d.head_tilt_rad = 0.25;
  const std::vector<std::uint8_t> b = encode_observer_datagram(d);
  const std::vector<std::uint8_t> expect_head = {
      'T', 'W', 'O', 'S', 1, 0, 32, 0,                      // magic, version, flags, length
      1, 0, 0, 0,                                           // seq
      0x00, 0xCA, 0x9A, 0x3B, 0, 0, 0, 0,                   // stamp_ns = 1e9
      0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x80, 0x3E};      // 0.5f, 0.25f
  ASSERT_EQ(b.size(), 32U);
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.begin() + 28), expect_head);
  EXPECT_EQ(load_u32_le(b.data() + 28), crc32_ieee(std::span(b).first(28)));
}

TEST(ObserverDatagram, RoundTripsEveryLayout) {
  for (int flags = 0; flags < 8; ++flags) {
    ObserverDatagram d = full_sample();
    d.has_trunk = flags & 1;
    d.has_field_pose = flags & 2;
    d.has_field_cov = (flags & 4) && d.has_field_pose;
    if (!d.has_trunk) d.trunk_pitch_rad = d.trunk_roll_rad = 0.0;
    if (!d.has_field_pose) d.field_x_m = d.field_y_m = d.field_theta_rad = 0.0;
    if (!d.has_field_cov) d.field_cov = {};
    ObserverDatagram back;
    const auto bytes = encode_observer_datagram(d);
    ASSERT_EQ(decode_observer_datagram(bytes, back).result, ObserverDatagramResult::kOk) << flags;
    expect_same(back, d);
    EXPECT_TRUE(looks_like_observer_datagram(bytes));
  }
}

struct Bad {
  const char* what;
  void (*mutate)(std::vector<std::uint8_t>&);
  ObserverDatagramResult expected;
  const char* field;
};

void fix_crc(std::vector<std::uint8_t>& b) {
  store_u32_le(b.data() + b.size() - 4, crc32_ieee(std::span(b).first(b.size() - 4)));
}
void put_f32_at(std::vector<std::uint8_t>& b, std::size_t at, float v) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, 4);
  store_u32_le(b.data() + at, bits);
  fix_crc(b);
}

const Bad kBad[] = {
    {"short", [](auto& b) { b.resize(31); }, ObserverDatagramResult::kTooShort, "size"},
    {"magic", [](auto& b) { b[3] = 'X'; }, ObserverDatagramResult::kBadMagic, "magic"},
    {"version", [](auto& b) { b[4] = 2; }, ObserverDatagramResult::kBadVersion, "version"},
    {"unknown flag", [](auto& b) { b[5] |= 0x10; }, ObserverDatagramResult::kBadFlags, "flags"},
    {"cov without pose", [](auto& b) { b[5] = kObsHasFieldCov; },
     ObserverDatagramResult::kBadFlags, "flags"},
    {"length field", [](auto& b) { b[6] = 200; }, ObserverDatagramResult::kBadLength, "length"},
    {"truncated", [](auto& b) { b.resize(b.size() - 1); }, ObserverDatagramResult::kBadLength,
     "length"},
    {"flags disagree with length", [](auto& b) { b[5] &= ~kObsHasTrunk; },
     ObserverDatagramResult::kBadLength, "length"},
    {"bit flip", [](auto& b) { b[21] ^= 0x01; }, ObserverDatagramResult::kBadChecksum, "crc32"},
    {"nan pan", [](auto& b) { put_f32_at(b, 20, std::numeric_limits<float>::quiet_NaN()); },
     ObserverDatagramResult::kBadValue, "head_pan_rad"},
    {"tilt 7 rad", [](auto& b) { put_f32_at(b, 24, 7.0F); }, ObserverDatagramResult::kBadValue,
     "head_tilt_rad"},
    {"inf roll", [](auto& b) { put_f32_at(b, 32, std::numeric_limits<float>::infinity()); },
     ObserverDatagramResult::kBadValue, "trunk_roll_rad"},
    {"x 150 m", [](auto& b) { put_f32_at(b, 36, 150.0F); }, ObserverDatagramResult::kBadValue,
     "field_x_m"},
    {"negative variance", [](auto& b) { put_f32_at(b, 48, -1.0F); },
     ObserverDatagramResult::kBadValue, "cov_xx_m2"},
};

TEST(ObserverDatagram, MalformedIsRejectedNamingTheField) {
  for (const Bad& c : kBad) {
    auto b = encode_observer_datagram(full_sample());
    c.mutate(b);
    ObserverDatagram out;
    out.seq = 99;
    const ObserverDecodeError e = decode_observer_datagram(b, out);
    EXPECT_EQ(e.result, c.expected) << c.what << ": " << e.describe();
    EXPECT_STREQ(e.field, c.field) << c.what;
    EXPECT_EQ(out.seq, 99U) << c.what;  // untouched
  }
  auto b = encode_observer_datagram(full_sample());
  put_f32_at(b, 24, 7.0F);
  ObserverDatagram out;
  EXPECT_EQ(decode_observer_datagram(b, out).describe(), "bad_value: head_tilt_rad = 7");
}

TEST(ObserverDatagram, NimbroDatagramsDoNotLookLikeOne) {
  const std::vector<std::uint8_t> nimbro(154, 0);
  EXPECT_FALSE(looks_like_observer_datagram(nimbro));
  EXPECT_FALSE(looks_like_observer_datagram({}));
}

}  // namespace
}  // namespace twinsight::net
