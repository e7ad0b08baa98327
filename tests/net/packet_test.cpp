#include "twinsight/net/nimbro_packet.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "net/fixtures.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {
namespace {

using testing::all_fixtures;
using testing::fixture_datagrams;
using testing::fixture_published;

TEST(NimbroPacket, Md5HexRoundTripAndWireBytes) {
  const auto w = md5_from_hex(kRobotHeadingMd5Hex);
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(*w, kRobotHeadingMd5);
  EXPECT_EQ(md5_to_hex(*w), kRobotHeadingMd5Hex);
  std::uint8_t b[4];
  store_u32_le(b, (*w)[0]);
  EXPECT_EQ(b[0], 0x77);  // README: on the wire as 778d4903 ...
  EXPECT_EQ(b[3], 0x03);
  EXPECT_FALSE(md5_from_hex("03498d775622aafa1a40a02da1ef7cc").has_value());
  EXPECT_FALSE(md5_from_hex("03498d775622aafa1a40a02da1ef7ccz").has_value());
}

TEST(NimbroPacket, ParsesEveryFixtureHeader) {
  for (const auto& f : all_fixtures()) {
    SCOPED_TRACE(f.name);
    const auto dgs = fixture_datagrams(f.name);
    ASSERT_EQ(dgs.size(), f.datagrams);
    std::size_t firsts = 0;
    for (const auto& d : dgs) {
      PacketView v;
      ASSERT_EQ(parse_packet(d, v), PacketResult::kOk);
      if (v.kind == PacketKind::kFirst) {
        EXPECT_EQ(v.frag_id, 0);
        EXPECT_EQ(v.msg_id, firsts);  // one counter per sender, from 0
        EXPECT_EQ(v.topic_msg_counter, firsts + 1);  // per topic, from 1
        EXPECT_EQ(v.topic_name, f.topic);
        EXPECT_EQ(v.topic_type, f.type);
        EXPECT_EQ(md5_to_hex(v.md5), f.md5);
        EXPECT_EQ(v.flags, f.bz2 ? kFlagCompressed : 0);
        ++firsts;
      } else {
        EXPECT_GT(v.frag_id, 0);
      }
    }
    EXPECT_EQ(firsts, f.messages);
  }
}

TEST(NimbroPacket, RejectsMalformedDatagrams) {
  const auto dgs = fixture_datagrams("robot_heading_plain");
  PacketView v;
  std::vector<std::uint8_t> d = dgs[0];
  EXPECT_EQ(parse_packet(std::span(d.data(), 3), v), PacketResult::kTooShort);
  EXPECT_EQ(parse_packet(std::span(d.data(), 153), v), PacketResult::kTooShort);
  EXPECT_EQ(parse_packet(std::span(d.data(), 154), v), PacketResult::kOk);  // empty payload
  std::vector<std::uint8_t> big(1445, 0);
  big[0] = 1;
  EXPECT_EQ(parse_packet(big, v), PacketResult::kTooLong);
  big.resize(1444);
  EXPECT_EQ(parse_packet(big, v), PacketResult::kOk);
  const std::vector<std::uint8_t> empty_data = {1, 0, 0, 0};
  EXPECT_EQ(parse_packet(empty_data, v), PacketResult::kTooShort);

  auto no_nul = d;
  std::memset(no_nul.data() + 4, 'a', 64);
  EXPECT_EQ(parse_packet(no_nul, v), PacketResult::kBadName);
  auto empty_name = d;
  empty_name[4] = 0;
  EXPECT_EQ(parse_packet(empty_name, v), PacketResult::kBadName);
  auto ctrl = d;
  ctrl[5] = 0x07;
  EXPECT_EQ(parse_packet(ctrl, v), PacketResult::kBadName);
  auto bad_type = d;
  bad_type[68 + 2] = 0xff;
  EXPECT_EQ(parse_packet(bad_type, v), PacketResult::kBadType);
}

// Rebuilds each fixture message from its published payload and checks that encode_message
// reproduces the real sender's datagrams byte for byte (bz2 included: block size 3).
TEST(NimbroPacket, EncoderReproducesFixturesByteForByte) {
  for (const auto& f : all_fixtures()) {
    SCOPED_TRACE(f.name);
    const auto dgs = fixture_datagrams(f.name);
    const auto pub = fixture_published(f.name);
    ASSERT_EQ(pub.size(), f.messages);
    std::size_t next = 0;
    std::size_t identical = 0;
    for (std::size_t i = 0; i < pub.size(); ++i) {
      OutgoingMessage m;
      m.topic = f.topic;
      m.type = f.type;
      m.md5 = *md5_from_hex(f.md5);
      m.msg_id = static_cast<std::uint16_t>(i);
      m.topic_msg_counter = static_cast<std::uint16_t>(i + 1);
      m.compress_bz2 = f.bz2;
      m.payload = pub[i];
      const auto enc = encode_message(m);
      ASSERT_LE(next + enc.size(), dgs.size());
      bool same = true;
      for (std::size_t k = 0; k < enc.size(); ++k) same = same && enc[k] == dgs[next + k];
      if (same) ++identical;
      next += enc.size();
    }
    EXPECT_EQ(next, dgs.size());
    EXPECT_EQ(identical, f.messages);
  }
}

TEST(NimbroPacket, EncoderFragmentLayout) {
  OutgoingMessage m;
  m.topic = "/t";
  m.type = "x/Y";
  m.msg_id = 7;
  m.topic_msg_counter = 9;
  for (std::size_t size : {0U, 1U, 1290U, 1291U, 2730U, 2731U, 10000U}) {
    SCOPED_TRACE(size);
    m.payload.resize(size);
    for (std::size_t i = 0; i < size; ++i) m.payload[i] = static_cast<std::uint8_t>(i * 31);
    const auto enc = encode_message(m);
    const std::size_t expect_data = size <= 1290 ? 0 : (size - 1290 + 1439) / 1440;
    ASSERT_EQ(enc.size(), 1 + expect_data);
    std::vector<std::uint8_t> joined;
    for (std::size_t k = 0; k < enc.size(); ++k) {
      PacketView v;
      ASSERT_EQ(parse_packet(enc[k], v), PacketResult::kOk);
      EXPECT_EQ(v.frag_id, k);
      EXPECT_EQ(v.msg_id, 7);
      EXPECT_LE(enc[k].size(), kMaxDatagramBytes);
      if (k == 0) {
        EXPECT_EQ(v.remaining_packets, expect_data);
        EXPECT_EQ(v.topic_msg_counter, 9);
        EXPECT_EQ(v.flags, 0);
      } else {
        // fragment n sits at payload offset 1290 + (n-1)*1440
        EXPECT_EQ(v.payload[0], m.payload[1290 + (k - 1) * 1440]);
      }
      joined.insert(joined.end(), v.payload.begin(), v.payload.end());
    }
    EXPECT_EQ(joined, m.payload);
  }
}

TEST(NimbroPacket, LongNamesAreTruncatedLikeTheReference) {
  OutgoingMessage m;
  m.topic = std::string(100, 'a');
  m.type = "t/T";
  const auto enc = encode_message(m);
  PacketView v;
  ASSERT_EQ(parse_packet(enc[0], v), PacketResult::kOk);
  EXPECT_EQ(v.topic_name, std::string(63, 'a'));
}

}  // namespace
}  // namespace twinsight::net
