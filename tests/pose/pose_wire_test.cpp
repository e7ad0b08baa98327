#include "twinsight/pose/pose_wire.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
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

/// `p` encodes to `golden` (of `size` bytes), which decodes into `back` equal to `p`.
void expect_golden(const PosePacket& p, const std::vector<std::uint8_t>& golden, std::size_t size,
                   PosePacket& back) {
  ASSERT_EQ(golden.size(), size);
  EXPECT_EQ(encoded(p), golden);
  ASSERT_EQ(decode(golden.data(), golden.size(), key32(), back), DecodeResult::kOk);
  EXPECT_EQ(back, p);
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
  PosePacket back;
  ASSERT_NO_FATAL_FAILURE(expect_golden(p, golden, 132, back));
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
  PosePacket back;
  ASSERT_NO_FATAL_FAILURE(expect_golden(p, golden, 112, back));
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

using Bytes = std::vector<std::uint8_t>;

struct MalformedCase {
  const char* name;
  std::function<Bytes(Bytes valid)> make;
  DecodeResult expected;
};

/// The valid packet with byte `i` (counted from the end when negative) changed by `edit`.
std::function<Bytes(Bytes)> with_byte(std::ptrdiff_t i, std::function<void(std::uint8_t&)> edit) {
  return [i, edit](Bytes v) {
    edit(v[i >= 0 ? static_cast<std::size_t>(i) : v.size() - static_cast<std::size_t>(-i)]);
    return v;
  };
}
std::function<Bytes(Bytes)> set_byte(std::ptrdiff_t i, std::uint8_t value) {
  return with_byte(i, [value](std::uint8_t& b) { b = value; });
}
std::function<Bytes(Bytes)> flip_bits(std::ptrdiff_t i, std::uint8_t mask) {
  return with_byte(i, [mask](std::uint8_t& b) { b ^= mask; });
}
std::function<Bytes(Bytes)> add_to_byte(std::ptrdiff_t i, int delta) {
  return with_byte(i, [delta](std::uint8_t& b) { b = static_cast<std::uint8_t>(b + delta); });
}
/// The valid packet cut or padded (with `fill`) to `size` bytes.
std::function<Bytes(Bytes)> resized(std::size_t size, std::uint8_t fill = 0) {
  return [size, fill](Bytes v) {
    v.resize(size, fill);
    return v;
  };
}

const std::vector<MalformedCase>& malformed_cases() {
  static const std::vector<MalformedCase> k = {
      {"empty", resized(0), DecodeResult::kTooShort},
      {"one byte short of the minimum", resized(kMinPacketSize - 1), DecodeResult::kTooShort},
      {"magic only",
       [](Bytes) {
         return Bytes{'T', 'W', 'S', 'P'};
       },
       DecodeResult::kTooShort},
      {"bad magic", set_byte(0, 'X'), DecodeResult::kBadMagic},
      {"NimbRo-like zeros", [](Bytes v) { return Bytes(v.size(), 0); }, DecodeResult::kBadMagic},
      {"version 0", set_byte(4, 0), DecodeResult::kBadVersion},
      {"version 3", set_byte(4, 3), DecodeResult::kBadVersion},
      {"count 17", set_byte(5, 17), DecodeResult::kTooManyRobots},
      {"count 255", set_byte(5, 255), DecodeResult::kTooManyRobots},
      {"count says one more robot", add_to_byte(5, 1), DecodeResult::kBadLength},
      {"count says one robot fewer", add_to_byte(5, -1), DecodeResult::kBadLength},
      {"truncated by one byte", [](Bytes v) { return resized(v.size() - 1)(v); },
       DecodeResult::kBadLength},
      {"truncated MAC", resized(packet_size(3) - kMacSize), DecodeResult::kBadLength},
      {"one trailing byte", [](Bytes v) { return resized(v.size() + 1)(v); },
       DecodeResult::kBadLength},
      {"oversized datagram", resized(65507, 0x55), DecodeResult::kBadLength},
      {"flipped header byte (seq)", flip_bits(16, 0x01), DecodeResult::kBadMac},
      {"flipped reserved byte", flip_bits(10, 0x80), DecodeResult::kBadMac},
      {"flipped robot byte", flip_bits(kHeaderSize + 8, 0x10), DecodeResult::kBadMac},
      {"flipped MAC byte", flip_bits(-1, 0x01), DecodeResult::kBadMac},
      {"zeroed MAC",
       [](Bytes v) {
         std::fill(v.end() - kMacSize, v.end(), 0);
         return v;
       },
       DecodeResult::kBadMac},
      {"robot removed, count fixed",
       [](Bytes v) {
         v.erase(v.begin() + kHeaderSize, v.begin() + kHeaderSize + kRobotRecordSize);
         --v[5];
         return v;
       },
       DecodeResult::kBadMac},
  };
  return k;
}

TEST(PoseWire, MalformedInputsGiveTheRightResult) {
  const auto valid = encoded(sample_packet(3));
  for (const MalformedCase& c : malformed_cases()) {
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

/// One call on a ReplayWindow and what it must answer.
struct WindowStep {
  enum class Call : std::uint8_t { kCheck, kCheckAndUpdate };
  Call call;
  std::uint64_t seq;
  DecodeResult expected;
};

void run_steps(ReplayWindow& w, const std::vector<WindowStep>& steps) {
  for (const WindowStep& s : steps) {
    const bool update = s.call == WindowStep::Call::kCheckAndUpdate;
    EXPECT_EQ(update ? w.check_and_update(s.seq) : w.check(s.seq), s.expected)
        << (update ? "check_and_update(" : "check(") << s.seq << ")";
  }
}

TEST(ReplayWindow, AcceptsEachNumberOnceWithinTheWindow) {
  using C = WindowStep::Call;
  constexpr DecodeResult kOk = DecodeResult::kOk, kReplayed = DecodeResult::kReplayed;
  ReplayWindow w;
  EXPECT_TRUE(w.empty());
  run_steps(w, {{C::kCheckAndUpdate, 0, kOk},
                {C::kCheckAndUpdate, 0, kReplayed},
                {C::kCheckAndUpdate, 10, kOk},
                {C::kCheckAndUpdate, 10, kReplayed},
                // Out of order but inside the window: accepted once.
                {C::kCheckAndUpdate, 12, kOk},
                {C::kCheckAndUpdate, 11, kOk},
                {C::kCheckAndUpdate, 11, kReplayed},
                {C::kCheckAndUpdate, 5, kOk},
                {C::kCheckAndUpdate, 5, kReplayed}});
  EXPECT_EQ(w.highest(), 12U);
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  run_steps(w, {// Slide so that 12 is exactly 64 behind: out of the window.
                {C::kCheckAndUpdate, 76, kOk},
                {C::kCheck, 12, kReplayed},
                {C::kCheck, 13, kOk},  // 63 behind, never seen
                {C::kCheck, 11, kReplayed},
                // check() does not change the window.
                {C::kCheck, 13, kOk},
                {C::kCheckAndUpdate, 13, kOk},
                {C::kCheck, 13, kReplayed},
                // A jump beyond the window clears it.
                {C::kCheckAndUpdate, 1000, kOk},
                {C::kCheck, 936, kReplayed},
                {C::kCheck, 937, kOk},
                {C::kCheck, 999, kOk},
                {C::kCheck, 76, kReplayed},
                {C::kCheckAndUpdate, kMax, kOk},
                {C::kCheckAndUpdate, kMax, kReplayed}});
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
