#include "twinsight/pose/pose_wire.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "pose/test_util.hpp"

namespace twinsight::pose {
namespace {

std::vector<std::uint8_t> key32() { return test::test_key().bytes(); }

std::vector<std::uint8_t> from_hex(const std::string& h) {
  std::vector<std::uint8_t> b;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2) {
    b.push_back(static_cast<std::uint8_t>(std::stoi(h.substr(i, 2), nullptr, 16)));
  }
  return b;
}

RobotPose sample_robot(int i) {
  RobotPose r;
  r.robot_id = static_cast<std::uint8_t>(i);
  r.state = static_cast<std::uint16_t>(kVisible | kHeadingIdentified | kFieldPositionValid);
  r.x_m = 1.0F + static_cast<float>(i);
  r.y_m = -0.5F * static_cast<float>(i);
  r.field_x_m = 3.25F;
  r.field_y_m = -2.0F;
  r.heading_rad = 0.1F * static_cast<float>(i) - 1.0F;
  r.vx_m_s = 0.2F;
  r.vy_m_s = -0.3F;
  r.cov_xx_m2 = 0.01F;
  r.cov_xy_m2 = -0.001F;
  r.cov_yy_m2 = 0.02F;
  r.confidence = 0.875F;
  r.age_ms = static_cast<std::uint32_t>(33 * i);
  return r;
}

PosePacket sample_packet(std::size_t robots) {
  PosePacket p;
  p.team_id = 7;
  p.observer_id = 2;
  p.seq = 1000;
  p.stamp_ns = 123'456'789'012;
  p.flags = kObserverPoseKnown;
  p.observer_field_x_m = -4.5F;
  p.observer_field_y_m = 1.25F;
  p.observer_field_heading_rad = 3.0F;
  for (std::size_t i = 0; i < robots; ++i) p.robots.push_back(sample_robot(static_cast<int>(i)));
  return p;
}

std::vector<std::uint8_t> encoded(const PosePacket& p) {
  std::vector<std::uint8_t> out;
  EXPECT_EQ(encode(p, key32(), out), EncodeResult::kOk);
  return out;
}

TEST(PoseWire, SizesMatchTheByteTable) {
  EXPECT_EQ(kHeaderSize, 64U);
  EXPECT_EQ(kHeaderSizeV1, 44U);
  EXPECT_EQ(kRobotRecordSize, 52U);
  EXPECT_EQ(packet_size(0), 80U);
  EXPECT_EQ(packet_size(kMaxRobots), 912U);
  EXPECT_EQ(packet_size(0, kWireVersionV1), 60U);
  EXPECT_EQ(packet_size(kMaxRobots, kWireVersionV1), 892U);
  EXPECT_EQ(packet_size(0, 3), kMacSize);  // unknown version: no header
  EXPECT_LE(kMaxPacketSize, 1400U);  // fits this machine's 1400-byte MTU, unfragmented
  for (std::size_t n : {0U, 1U, 5U, 16U})
    EXPECT_EQ(encoded(sample_packet(n)).size(), packet_size(n));
}

/// The documented test vector's packet (docs/pose_packet.md), in wire version `version`.
PosePacket golden_packet(std::uint8_t version) {
  PosePacket p;
  p.version = version;
  p.team_id = 0x1234;
  p.observer_id = 0x42;
  p.flags = kObserverPoseKnown;
  p.seq = 0x0102030405060708ULL;
  p.stamp_ns = -2;
  p.observer_field_x_m = 1.5F;
  p.observer_field_y_m = -2.25F;
  p.observer_field_heading_rad = 0.5F;
  RobotPose r;
  r.robot_id = 3;
  r.state = 0x25;
  r.x_m = 1.0F;
  r.y_m = 0.5F;
  r.field_x_m = 2.5F;
  r.field_y_m = -1.0F;
  r.heading_rad = 3.0F;
  r.vx_m_s = 0.25F;
  r.vy_m_s = -0.125F;
  r.cov_xx_m2 = 0.0625F;
  r.cov_xy_m2 = 0.0F;
  r.cov_yy_m2 = 0.125F;
  r.confidence = 0.75F;
  r.age_ms = 40;
  p.robots.push_back(r);
  if (version == kWireVersion) {
    p.frame = PoseFrame::kField;
    p.inputs = 0xDF;  // heading, head joints, field pose fresh; trunk missing; chain camera
    p.observer_cov_xx_m2 = 0.0625F;
    p.observer_cov_yy_m2 = 0.125F;
    p.observer_cov_theta_rad2 = 0.25F;
  }
  return p;
}

// Golden vectors computed independently with Python's struct + hmac (see docs/pose_packet.md):
// a change of layout breaks these tests.
TEST(PoseWire, MatchesGoldenVectorV2) {
  const PosePacket p = golden_packet(kWireVersion);
  const std::vector<std::uint8_t> golden = from_hex(
      "545753500201341242000000010000000807060504030201feffffffffffffff0000c03f000010c00000003f"
      "0100df000000803d000000000000003e0000803e"
      "030025000000803f0000003f00002040000080bf000040400000803e000000be0000803d000000000000003e"
      "0000403f28000000f150949eb43849ed930f980e32718df9");
  ASSERT_EQ(golden.size(), 132U);
  EXPECT_EQ(encoded(p), golden);
  PosePacket back;
  ASSERT_EQ(decode(golden.data(), golden.size(), key32(), back), DecodeResult::kOk);
  EXPECT_EQ(back, p);
  EXPECT_EQ(input_state(back.inputs, ObserverInputBit::kTrunk), InputState::kMissing);
  EXPECT_EQ(input_state(back.inputs, ObserverInputBit::kFieldPose), InputState::kFresh);
  EXPECT_EQ(back.inputs & kInputsStaticCamera, 0);
}

// The previous version still decodes (and encodes, for receivers not yet updated).
TEST(PoseWire, MatchesGoldenVectorV1) {
  const PosePacket p = golden_packet(kWireVersionV1);
  const std::vector<std::uint8_t> golden = from_hex(
      "545753500101341242000000010000000807060504030201feffffffffffffff0000c03f000010c00000003f"
      "030025000000803f0000003f00002040000080bf000040400000803e000000be0000803d000000000000003e"
      "0000403f28000000532e0958819ece75cb3049683b00268b");
  ASSERT_EQ(golden.size(), 112U);
  EXPECT_EQ(encoded(p), golden);
  PosePacket back;
  ASSERT_EQ(decode(golden.data(), golden.size(), key32(), back), DecodeResult::kOk);
  EXPECT_EQ(back, p);
  EXPECT_EQ(back.version, kWireVersionV1);
  EXPECT_EQ(back.frame, PoseFrame::kEgocentric);  // v2 fields at their defaults
  EXPECT_EQ(back.inputs, 0);
}

TEST(PoseWire, V1AndV2RoundTripAndRejectEachOthersLengths) {
  for (std::uint8_t v : {kWireVersionV1, kWireVersion}) {
    PosePacket p = sample_packet(3);
    p.version = v;
    if (v == kWireVersionV1) p.inputs = 0;
    auto bytes = encoded(p);
    ASSERT_EQ(bytes.size(), packet_size(3, v));
    PosePacket back;
    ASSERT_EQ(decode(bytes.data(), bytes.size(), key32(), back), DecodeResult::kOk) << int{v};
    EXPECT_EQ(back, p);
    bytes[4] = v == kWireVersion ? kWireVersionV1 : kWireVersion;  // claims the other layout
    EXPECT_EQ(check_framing(bytes.data(), bytes.size()), DecodeResult::kBadLength) << int{v};
  }
}

TEST(PoseWire, InputStateBitsAreIndependent) {
  std::uint16_t bits = kInputsStaticCamera;
  bits = with_input_state(bits, ObserverInputBit::kHeadJoints, InputState::kStale);
  bits = with_input_state(bits, ObserverInputBit::kFieldPose, InputState::kFresh);
  EXPECT_EQ(bits, kInputsStaticCamera | (2U << 2) | (3U << 6));
  EXPECT_EQ(input_state(bits, ObserverInputBit::kHeading), InputState::kNotUsed);
  bits = with_input_state(bits, ObserverInputBit::kHeadJoints, InputState::kFresh);
  EXPECT_EQ(input_state(bits, ObserverInputBit::kHeadJoints), InputState::kFresh);
  EXPECT_EQ(input_state(bits, ObserverInputBit::kFieldPose), InputState::kFresh);
}

TEST(PoseWire, RoundTripZeroAndMaxRobots) {
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, kMaxRobots}) {
    const PosePacket p = sample_packet(n);
    const auto bytes = encoded(p);
    PosePacket back;
    ASSERT_EQ(decode(bytes.data(), bytes.size(), key32(), back), DecodeResult::kOk) << n;
    EXPECT_EQ(back, p) << n;
    EXPECT_EQ(back.robots.size(), n);
  }
}

TEST(PoseWire, RoundTripEdgeValues) {
  PosePacket p;
  p.team_id = 0xFFFF;
  p.observer_id = 0xFFFF;
  p.seq = std::numeric_limits<std::uint64_t>::max();
  p.stamp_ns = std::numeric_limits<std::int64_t>::min();
  p.flags = 0xFFFFFFFFU;
  p.observer_field_x_m = std::numeric_limits<float>::max();
  p.observer_field_y_m = -std::numeric_limits<float>::max();
  p.observer_field_heading_rad = std::numeric_limits<float>::denorm_min();
  RobotPose a;
  a.robot_id = 0;
  a.state = 0xFFFF;
  a.x_m = -0.0F;
  a.y_m = std::numeric_limits<float>::infinity();
  a.field_x_m = -std::numeric_limits<float>::infinity();
  a.field_y_m = std::numeric_limits<float>::min();
  a.heading_rad = static_cast<float>(std::acos(-1.0));
  a.confidence = 1.0F;
  a.age_ms = std::numeric_limits<std::uint32_t>::max();
  RobotPose b;  // all defaults: unidentified
  p.robots = {a, b};
  auto bytes = encoded(p);
  PosePacket back;
  ASSERT_EQ(decode(bytes.data(), bytes.size(), key32(), back), DecodeResult::kOk);
  EXPECT_EQ(back, p);
  EXPECT_TRUE(std::signbit(back.robots[0].x_m));
  EXPECT_EQ(back.robots[1].robot_id, kUnidentifiedRobot);

  // NaN never compares equal: check its bits survive.
  p.robots[0].cov_xy_m2 = std::numeric_limits<float>::quiet_NaN();
  bytes = encoded(p);
  ASSERT_EQ(decode(bytes.data(), bytes.size(), key32(), back), DecodeResult::kOk);
  EXPECT_EQ(std::memcmp(&back.robots[0].cov_xy_m2, &p.robots[0].cov_xy_m2, 4), 0);
}

TEST(PoseWire, EncoderWritesThePacketsVersionAndRefusesUnknownOnes) {
  PosePacket p = sample_packet(1);
  EXPECT_EQ(encoded(p)[4], kWireVersion);
  p.version = kWireVersionV1;
  EXPECT_EQ(encoded(p)[4], kWireVersionV1);
  EXPECT_EQ(std::memcmp(encoded(p).data(), "TWSP", 4), 0);
  p.version = 9;
  std::vector<std::uint8_t> out{1};
  EXPECT_EQ(encode(p, key32(), out), EncodeResult::kBadVersion);
  EXPECT_TRUE(out.empty());
}

TEST(PoseWire, EncoderRefusesTooManyRobotsAndShortKeys) {
  std::vector<std::uint8_t> out{1, 2, 3};
  EXPECT_EQ(encode(sample_packet(kMaxRobots + 1), key32(), out), EncodeResult::kTooManyRobots);
  EXPECT_TRUE(out.empty());
  const std::vector<std::uint8_t> short_key(kMinKeySize - 1, 0xAB);
  EXPECT_EQ(encode(sample_packet(1), short_key, out), EncodeResult::kKeyTooShort);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(encode(sample_packet(1), nullptr, 32, out), EncodeResult::kKeyTooShort);
  const std::vector<std::uint8_t> min_key(kMinKeySize, 0xAB);
  EXPECT_EQ(encode(sample_packet(1), min_key, out), EncodeResult::kOk);
}

struct MalformedCase {
  const char* name;
  std::vector<std::uint8_t> (*make)(std::vector<std::uint8_t> valid);
  DecodeResult expected;
};

const MalformedCase kMalformed[] = {
    {"empty", [](std::vector<std::uint8_t>) { return std::vector<std::uint8_t>{}; },
     DecodeResult::kTooShort},
    {"one byte short of the minimum",
     [](std::vector<std::uint8_t> v) {
       v.resize(kMinPacketSize - 1);
       return v;
     },
     DecodeResult::kTooShort},
    {"magic only",
     [](std::vector<std::uint8_t>) {
       return std::vector<std::uint8_t>{'T', 'W', 'S', 'P'};
     },
     DecodeResult::kTooShort},
    {"bad magic",
     [](std::vector<std::uint8_t> v) {
       v[0] = 'X';
       return v;
     },
     DecodeResult::kBadMagic},
    {"NimbRo-like zeros",
     [](std::vector<std::uint8_t> v) { return std::vector<std::uint8_t>(v.size(), 0); },
     DecodeResult::kBadMagic},
    {"version 0",
     [](std::vector<std::uint8_t> v) {
       v[4] = 0;
       return v;
     },
     DecodeResult::kBadVersion},
    {"version 3",
     [](std::vector<std::uint8_t> v) {
       v[4] = 3;
       return v;
     },
     DecodeResult::kBadVersion},
    {"count 17",
     [](std::vector<std::uint8_t> v) {
       v[5] = 17;
       return v;
     },
     DecodeResult::kTooManyRobots},
    {"count 255",
     [](std::vector<std::uint8_t> v) {
       v[5] = 255;
       return v;
     },
     DecodeResult::kTooManyRobots},
    {"count says one more robot",
     [](std::vector<std::uint8_t> v) {
       ++v[5];
       return v;
     },
     DecodeResult::kBadLength},
    {"count says one robot fewer",
     [](std::vector<std::uint8_t> v) {
       --v[5];
       return v;
     },
     DecodeResult::kBadLength},
    {"truncated by one byte",
     [](std::vector<std::uint8_t> v) {
       v.pop_back();
       return v;
     },
     DecodeResult::kBadLength},
    {"truncated MAC",
     [](std::vector<std::uint8_t> v) {
       return std::vector<std::uint8_t>(v.begin(), v.begin() + (packet_size(3) - kMacSize));
     },
     DecodeResult::kBadLength},
    {"one trailing byte",
     [](std::vector<std::uint8_t> v) {
       v.push_back(0);
       return v;
     },
     DecodeResult::kBadLength},
    {"oversized datagram",
     [](std::vector<std::uint8_t> v) {
       v.resize(65507, 0x55);
       return v;
     },
     DecodeResult::kBadLength},
    {"flipped header byte (seq)",
     [](std::vector<std::uint8_t> v) {
       v[16] ^= 0x01;
       return v;
     },
     DecodeResult::kBadMac},
    {"flipped reserved byte",
     [](std::vector<std::uint8_t> v) {
       v[10] ^= 0x80;
       return v;
     },
     DecodeResult::kBadMac},
    {"flipped robot byte",
     [](std::vector<std::uint8_t> v) {
       v[kHeaderSize + 8] ^= 0x10;
       return v;
     },
     DecodeResult::kBadMac},
    {"flipped MAC byte",
     [](std::vector<std::uint8_t> v) {
       v.back() ^= 0x01;
       return v;
     },
     DecodeResult::kBadMac},
    {"zeroed MAC",
     [](std::vector<std::uint8_t> v) {
       std::fill(v.end() - kMacSize, v.end(), 0);
       return v;
     },
     DecodeResult::kBadMac},
    {"robot removed, count fixed",
     [](std::vector<std::uint8_t> v) {
       v.erase(v.begin() + kHeaderSize, v.begin() + kHeaderSize + kRobotRecordSize);
       --v[5];
       return v;
     },
     DecodeResult::kBadMac},
};

TEST(PoseWire, MalformedInputsGiveTheRightResult) {
  const auto valid = encoded(sample_packet(3));
  for (const MalformedCase& c : kMalformed) {
    const auto bytes = c.make(valid);
    PosePacket out = sample_packet(0);
    out.seq = 42;
    const DecodeResult r = decode(bytes.data(), bytes.size(), key32(), out);
    EXPECT_EQ(r, c.expected) << c.name << ": got " << to_string(r);
    EXPECT_EQ(out.seq, 42U) << c.name << ": output written on failure";
    EXPECT_EQ(verify(bytes.data(), bytes.size(), key32().data(), key32().size()), c.expected)
        << c.name;
  }
}

TEST(PoseWire, NullDataIsTooShort) {
  PosePacket out;
  EXPECT_EQ(decode(nullptr, 0, key32(), out), DecodeResult::kTooShort);
  EXPECT_EQ(decode(nullptr, 100, key32(), out), DecodeResult::kTooShort);
}

TEST(PoseWire, WrongOrShortKeyIsBadMac) {
  const auto bytes = encoded(sample_packet(2));
  PosePacket out;
  auto other = key32();
  other[31] ^= 1;
  EXPECT_EQ(decode(bytes.data(), bytes.size(), other, out), DecodeResult::kBadMac);
  // (Not 0x00: HMAC zero-pads keys to the block size, so k and k||0x00 are the same key.)
  auto longer = key32();
  longer.push_back(1);
  EXPECT_EQ(decode(bytes.data(), bytes.size(), longer, out), DecodeResult::kBadMac);
  const auto full = key32();
  const std::vector<std::uint8_t> short_key(full.begin(), full.begin() + 15);
  EXPECT_EQ(decode(bytes.data(), bytes.size(), short_key, out), DecodeResult::kBadMac);
  EXPECT_EQ(decode(bytes.data(), bytes.size(), nullptr, 32, out), DecodeResult::kBadMac);
  EXPECT_EQ(decode(bytes.data(), bytes.size(), key32(), out), DecodeResult::kOk);
}

// Every single-bit flip anywhere in a packet is caught, and random mutations/garbage never
// decode (nor crash: this runs under ASan/UBSan too).
TEST(PoseWire, NoMutationDecodes) {
  const auto valid = encoded(sample_packet(2));
  const auto key = key32();
  PosePacket out;
  for (std::size_t bit = 0; bit < valid.size() * 8; ++bit) {
    auto v = valid;
    v[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    EXPECT_NE(decode(v.data(), v.size(), key, out), DecodeResult::kOk) << "bit " << bit;
  }
  std::mt19937 rng(12345);
  int ok = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> v = valid;
    switch (rng() % 3) {
      case 0: {
        const int flips = 1 + static_cast<int>(rng() % 8);
        for (int f = 0; f < flips; ++f)
          v[rng() % v.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
        break;
      }
      case 1:
        v.resize(rng() % (kMaxPacketSize + 20));
        break;
      default:
        v.resize(rng() % (kMaxPacketSize + 20));
        for (auto& b : v) b = static_cast<std::uint8_t>(rng());
        if (v.size() >= 6 && (rng() % 2) != 0) {  // get past the framing checks
          std::memcpy(v.data(), kMagic, 4);
          v[4] = kWireVersion;
        }
        break;
    }
    if (v != valid && decode(v.data(), v.size(), key, out) == DecodeResult::kOk) ++ok;
  }
  EXPECT_EQ(ok, 0);
}

TEST(ReplayWindow, AcceptsEachNumberOnceWithinTheWindow) {
  ReplayWindow w;
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(w.check_and_update(0), DecodeResult::kOk);
  EXPECT_EQ(w.check_and_update(0), DecodeResult::kReplayed);
  EXPECT_EQ(w.check_and_update(10), DecodeResult::kOk);
  EXPECT_EQ(w.check_and_update(10), DecodeResult::kReplayed);
  // Out of order but inside the window: accepted once.
  EXPECT_EQ(w.check_and_update(12), DecodeResult::kOk);
  EXPECT_EQ(w.check_and_update(11), DecodeResult::kOk);
  EXPECT_EQ(w.check_and_update(11), DecodeResult::kReplayed);
  EXPECT_EQ(w.check_and_update(5), DecodeResult::kOk);
  EXPECT_EQ(w.check_and_update(5), DecodeResult::kReplayed);
  EXPECT_EQ(w.highest(), 12U);
  // Slide so that 12 is exactly 64 behind: out of the window.
  EXPECT_EQ(w.check_and_update(76), DecodeResult::kOk);
  EXPECT_EQ(w.check(12), DecodeResult::kReplayed);
  EXPECT_EQ(w.check(13), DecodeResult::kOk);  // 63 behind, never seen
  EXPECT_EQ(w.check(11), DecodeResult::kReplayed);
  // check() does not change the window.
  EXPECT_EQ(w.check(13), DecodeResult::kOk);
  EXPECT_EQ(w.check_and_update(13), DecodeResult::kOk);
  EXPECT_EQ(w.check(13), DecodeResult::kReplayed);
  // A jump beyond the window clears it.
  EXPECT_EQ(w.check_and_update(1000), DecodeResult::kOk);
  EXPECT_EQ(w.check(936), DecodeResult::kReplayed);
  EXPECT_EQ(w.check(937), DecodeResult::kOk);
  EXPECT_EQ(w.check(999), DecodeResult::kOk);
  EXPECT_EQ(w.check(76), DecodeResult::kReplayed);
  EXPECT_EQ(w.check_and_update(std::numeric_limits<std::uint64_t>::max()), DecodeResult::kOk);
  EXPECT_EQ(w.check_and_update(std::numeric_limits<std::uint64_t>::max()), DecodeResult::kReplayed);
}

TEST(ReplayWindow, EveryOrderOfAWindowIsAcceptedExactlyOnce) {
  std::mt19937 rng(7);
  std::vector<std::uint64_t> seqs(64);
  for (std::size_t i = 0; i < seqs.size(); ++i) seqs[i] = 500 + i;
  for (int trial = 0; trial < 50; ++trial) {
    std::shuffle(seqs.begin(), seqs.end(), rng);
    ReplayWindow w;
    w.update(500 + 63);  // newest first, then all others in random order
    int accepted = 1;
    for (std::uint64_t s : seqs) accepted += w.check_and_update(s) == DecodeResult::kOk ? 1 : 0;
    EXPECT_EQ(accepted, 64);
    for (std::uint64_t s : seqs) EXPECT_EQ(w.check(s), DecodeResult::kReplayed);
  }
}

TEST(ReplayFilter, WindowsArePerTeamAndObserver) {
  ReplayFilter f;
  EXPECT_EQ(f.check_and_update(1, 1, 100), DecodeResult::kOk);
  EXPECT_EQ(f.check_and_update(1, 2, 100), DecodeResult::kOk);
  EXPECT_EQ(f.check_and_update(2, 1, 100), DecodeResult::kOk);
  EXPECT_EQ(f.check_and_update(1, 1, 100), DecodeResult::kReplayed);
  EXPECT_EQ(f.sender_count(), 3U);
}

TEST(DecodeAndCheck, ReplayedPacketRejectedReorderedAcceptedOnce) {
  ReplayFilter f;
  const auto key = key32();
  PosePacket p = sample_packet(1);
  p.seq = 20;
  const auto a = encoded(p);
  p.seq = 19;
  const auto b = encoded(p);
  PosePacket out;
  EXPECT_EQ(decode_and_check(a.data(), a.size(), key.data(), key.size(), f, out),
            DecodeResult::kOk);
  EXPECT_EQ(out.seq, 20U);
  EXPECT_EQ(decode_and_check(a.data(), a.size(), key.data(), key.size(), f, out),
            DecodeResult::kReplayed);
  EXPECT_EQ(decode_and_check(b.data(), b.size(), key.data(), key.size(), f, out),
            DecodeResult::kOk);
  EXPECT_EQ(out.seq, 19U);
  EXPECT_EQ(decode_and_check(b.data(), b.size(), key.data(), key.size(), f, out),
            DecodeResult::kReplayed);
}

TEST(DecodeAndCheck, ForgedPacketDoesNotMoveTheWindow) {
  ReplayFilter f;
  const auto key = key32();
  PosePacket p = sample_packet(1);
  p.seq = 1'000'000;
  auto forged = encoded(p);
  forged[kHeaderSize + 4] ^= 0xFF;  // tamper after signing
  PosePacket out;
  EXPECT_EQ(decode_and_check(forged.data(), forged.size(), key.data(), key.size(), f, out),
            DecodeResult::kBadMac);
  EXPECT_EQ(f.sender_count(), 0U);
  p.seq = 5;
  const auto real = encoded(p);
  EXPECT_EQ(decode_and_check(real.data(), real.size(), key.data(), key.size(), f, out),
            DecodeResult::kOk);
}

TEST(PoseWire, ResultNames) {
  EXPECT_STREQ(to_string(DecodeResult::kOk), "ok");
  EXPECT_STREQ(to_string(DecodeResult::kTooShort), "too_short");
  EXPECT_STREQ(to_string(DecodeResult::kBadMagic), "bad_magic");
  EXPECT_STREQ(to_string(DecodeResult::kBadVersion), "bad_version");
  EXPECT_STREQ(to_string(DecodeResult::kBadLength), "bad_length");
  EXPECT_STREQ(to_string(DecodeResult::kBadMac), "bad_mac");
  EXPECT_STREQ(to_string(DecodeResult::kReplayed), "replayed");
  EXPECT_STREQ(to_string(DecodeResult::kTooManyRobots), "too_many_robots");
  EXPECT_EQ(static_cast<std::size_t>(DecodeResult::kTooManyRobots) + 1, kDecodeResultCount);
}

}  // namespace
}  // namespace twinsight::pose
