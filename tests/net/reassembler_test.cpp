#include "twinsight/net/reassembler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "net/fixtures.hpp"
#include "twinsight/net/bz2.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::net {
namespace {

using testing::all_fixtures;
using testing::fixture_datagrams;
using testing::fixture_published;
using Datagrams = std::vector<std::vector<std::uint8_t>>;

constexpr TimeNs kMs = 1'000'000;

// Groups a capture's datagrams by message (they arrive in send order: first, then data).
std::vector<Datagrams> by_message(const Datagrams& dgs) {
  std::vector<Datagrams> out;
  for (const auto& d : dgs) {
    if (d[0] == 0 && d[1] == 0) out.emplace_back();
    out.back().push_back(d);
  }
  return out;
}

std::vector<TopicSpec> heading_only() {
  return {{std::string(kRobotHeadingTopic), std::string(kRobotHeadingType), kRobotHeadingMd5}};
}

OutgoingMessage heading_msg(std::uint16_t msg_id, std::uint16_t counter, bool bz2 = false) {
  RobotHeadingMsg h;
  h.stamp_sec = 10;
  h.heading = 0.5F;
  OutgoingMessage m;
  m.topic = std::string(kRobotHeadingTopic);
  m.type = std::string(kRobotHeadingType);
  m.md5 = kRobotHeadingMd5;
  m.msg_id = msg_id;
  m.topic_msg_counter = counter;
  m.compress_bz2 = bz2;
  m.payload = serialize(h);
  return m;
}

OutgoingMessage big_msg(std::uint16_t msg_id, std::uint16_t counter, std::size_t size) {
  OutgoingMessage m;
  m.topic = "/test/big";
  m.type = "std_msgs/String";
  m.md5 = *md5_from_hex("992ce8a1687cec8c8bd883ec73ca41d1");
  m.msg_id = msg_id;
  m.topic_msg_counter = counter;
  m.payload.resize(size);
  for (std::size_t i = 0; i < size; ++i) m.payload[i] = static_cast<std::uint8_t>(i * 7 + msg_id);
  return m;
}

TEST(Reassembler, DecodesEveryFixtureByteForByte) {
  for (const auto& f : all_fixtures()) {
    SCOPED_TRACE(f.name);
    const auto dgs = fixture_datagrams(f.name);
    const auto pub = fixture_published(f.name);
    Reassembler r;
    std::size_t got = 0;
    TimeNs t = 0;
    for (const auto& d : dgs) {
      CompletedMessage m;
      const PushResult res = r.push(d, t += kMs, m);
      ASSERT_TRUE(res == PushResult::kComplete || res == PushResult::kPending) << to_string(res);
      if (res != PushResult::kComplete) continue;
      ASSERT_LT(got, pub.size());
      EXPECT_EQ(m.payload, pub[got]) << "message " << got;
      EXPECT_EQ(m.topic, f.topic);
      EXPECT_EQ(m.type, f.type);
      EXPECT_EQ(m.topic_msg_counter, got + 1);
      ++got;
    }
    EXPECT_EQ(got, f.messages);
    EXPECT_EQ(r.counters().reassembled, f.messages);
    EXPECT_EQ(r.counters().datagrams, f.datagrams);
    EXPECT_EQ(r.pending(), 0U);
  }
}

TEST(Reassembler, HeadingFixturesGiveThePublishedHeadings) {
  for (const char* name : {"robot_heading_plain", "robot_heading_bz2"}) {
    SCOPED_TRACE(name);
    Reassembler r({}, heading_only());
    int i = 0;
    TimeNs t = 0;
    for (const auto& d : fixture_datagrams(name)) {
      CompletedMessage m;
      ASSERT_EQ(r.push(d, t += 33 * kMs, m), PushResult::kComplete);
      RobotHeadingMsg h;
      ASSERT_EQ(deserialize(m.payload, h), RobotHeadingResult::kOk);
      EXPECT_EQ(h.heading, static_cast<float>(0.01 * i));
      EXPECT_EQ(stamp_ns(h), 1'700'000'000'000'000'000LL + (i / 30) * 1'000'000'000LL +
                                 (i % 30) * 33'333'333LL);
      ++i;
    }
    EXPECT_EQ(i, 150);
  }
}

TEST(Reassembler, ShuffledAndDuplicatedFragmentsWithinMessages) {
  for (const char* name : {"large_fragmented", "large_fragmented_bz2"}) {
    SCOPED_TRACE(name);
    const auto msgs = by_message(fixture_datagrams(name));
    const auto pub = fixture_published(name);
    std::mt19937 rng(1234);
    Reassembler r;
    std::size_t got = 0;
    std::size_t dups = 0;
    TimeNs t = 0;
    for (std::size_t i = 0; i < msgs.size(); ++i) {
      Datagrams order = msgs[i];
      // Duplicate one or two fragments (not the completing one: a later copy of a completed
      // message's fragment must be recognised too).
      const std::size_t n_dup = 1 + rng() % 2;
      for (std::size_t k = 0; k < n_dup; ++k) order.push_back(order[rng() % msgs[i].size()]);
      std::shuffle(order.begin(), order.end(), rng);
      dups += n_dup;
      for (const auto& d : order) {
        CompletedMessage m;
        if (r.push(d, t += kMs, m) == PushResult::kComplete) {
          EXPECT_EQ(m.payload, pub[i]);
          ++got;
        }
      }
    }
    EXPECT_EQ(got, pub.size());
    EXPECT_EQ(r.counters().dropped_duplicate, dups);
    EXPECT_EQ(r.counters().dropped_incomplete_evicted, 0U);
    EXPECT_EQ(r.pending(), 0U);
  }
}

TEST(Reassembler, ShuffledAcrossNeighbouringMessages) {
  const auto dgs = fixture_datagrams("large_fragmented");
  const auto pub = fixture_published("large_fragmented");
  std::mt19937 rng(99);
  Datagrams order = dgs;
  // Shuffle within windows of 3 messages (12 datagrams).
  for (std::size_t b = 0; b < order.size(); b += 12) {
    std::shuffle(order.begin() + static_cast<long>(b),
                 order.begin() + static_cast<long>(std::min(order.size(), b + 12)), rng);
  }
  Reassembler r;
  TimeNs t = 0;
  std::size_t delivered = 0;
  for (const auto& d : order) {
    CompletedMessage m;
    if (r.push(d, t += kMs, m) == PushResult::kComplete) {
      ASSERT_GE(m.topic_msg_counter, 1);
      EXPECT_EQ(m.payload, pub[m.topic_msg_counter - 1u]);  // matched to its own message
      ++delivered;
    }
  }
  // Messages completing behind a newer one are stale (newer data beats older data).
  EXPECT_EQ(delivered + r.counters().dropped_stale_counter, pub.size());
  EXPECT_GT(delivered, pub.size() / 3);
  EXPECT_EQ(r.pending(), 0U);
}

TEST(Reassembler, MissingFragmentLosesOnlyItsMessage) {
  const auto msgs = by_message(fixture_datagrams("large_fragmented"));
  Reassembler r;
  TimeNs t = 0;
  std::size_t got = 0;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    for (std::size_t k = 0; k < msgs[i].size(); ++k) {
      if (i == 5 && k == 2) continue;  // lost
      CompletedMessage m;
      if (r.push(msgs[i][k], t += kMs, m) == PushResult::kComplete) ++got;
    }
    if (i == 5 + 31) {
      EXPECT_EQ(r.counters().dropped_incomplete_evicted, 0U);
    }
  }
  EXPECT_EQ(got, msgs.size() - 1);
  // The incomplete one waits while other messages pass through (they complete at once)...
  EXPECT_EQ(r.pending(), 1U);
  EXPECT_EQ(r.counters().dropped_incomplete_evicted, 0U);
  // ...until 32 newer incomplete messages push it out.
  for (std::uint16_t i = 0; i < 32; ++i) {
    CompletedMessage m;
    EXPECT_EQ(r.push(encode_message(big_msg(1000 + i, 1000 + i, 3000))[0], t += kMs, m),
              PushResult::kPending);
  }
  EXPECT_EQ(r.counters().dropped_incomplete_evicted, 1U);
  EXPECT_EQ(r.pending(), 32U);
}

TEST(Reassembler, AtMost32PendingOldestEvicted) {
  Reassembler r;
  std::vector<Datagrams> enc;
  for (std::uint16_t i = 0; i < 40; ++i) enc.push_back(encode_message(big_msg(i, i + 1, 4000)));
  TimeNs t = 0;
  CompletedMessage m;
  for (const auto& e : enc) EXPECT_EQ(r.push(e[0], t += kMs, m), PushResult::kPending);
  EXPECT_EQ(r.pending(), 32U);
  EXPECT_EQ(r.counters().dropped_incomplete_evicted, 8U);
  std::size_t got = 0;
  for (std::size_t i = 8; i < 40; ++i) {
    for (std::size_t k = 1; k < enc[i].size(); ++k) {
      if (r.push(enc[i][k], t += kMs, m) == PushResult::kComplete) {
        EXPECT_EQ(m.msg_id, i);
        ++got;
      }
    }
  }
  EXPECT_EQ(got, 32U);
  EXPECT_EQ(r.pending(), 0U);
  // Evicted messages' data fragments cannot complete without their first packet.
  for (std::size_t k = 1; k < enc[0].size(); ++k) {
    EXPECT_EQ(r.push(enc[0][k], t += kMs, m), PushResult::kPending);
  }
}

TEST(Reassembler, DataBeforeFirstPacket) {
  Reassembler r;
  const auto enc = encode_message(big_msg(3, 1, 5000));
  CompletedMessage m;
  TimeNs t = 0;
  for (std::size_t k = enc.size() - 1; k > 0; --k) {
    EXPECT_EQ(r.push(enc[k], t += kMs, m), PushResult::kPending);
  }
  ASSERT_EQ(r.push(enc[0], t += kMs, m), PushResult::kComplete);
  EXPECT_EQ(m.payload, big_msg(3, 1, 5000).payload);
}

TEST(Reassembler, RejectsTruncatedOversizedAndForeignDatagrams) {
  Reassembler r({}, heading_only());
  CompletedMessage m;
  TimeNs t = 0;
  const auto good = encode_message(heading_msg(0, 1));
  auto truncated = good[0];
  truncated.resize(100);
  EXPECT_EQ(r.push(truncated, t += kMs, m), PushResult::kBadHeader);
  std::vector<std::uint8_t> oversized(1500, 0);
  EXPECT_EQ(r.push(oversized, t += kMs, m), PushResult::kBadHeader);
  EXPECT_EQ(r.push(std::vector<std::uint8_t>{1, 2}, t += kMs, m), PushResult::kBadHeader);
  EXPECT_EQ(r.counters().bad_header, 3U);

  // A 48-byte heading message that claims 2 data fragments: the first is short -> bad.
  auto wrong_size = good[0];
  wrong_size[148] = 2;
  EXPECT_EQ(r.push(wrong_size, t += kMs, m), PushResult::kPending);
  const std::vector<std::uint8_t> d1 = {1, 0, 0, 0, 0xAA};
  const std::vector<std::uint8_t> d2 = {2, 0, 0, 0, 0xBB};
  EXPECT_EQ(r.push(d1, t += kMs, m), PushResult::kPending);
  EXPECT_EQ(r.push(d2, t += kMs, m), PushResult::kBadFragment);
  // A data fragment beyond remaining_packets.
  EXPECT_EQ(r.push(std::vector<std::uint8_t>{5, 0, 0x84, 0x03, 1}, t += kMs, m),
            PushResult::kPending);
  const auto first900 = encode_message(heading_msg(900, 3))[0];
  EXPECT_EQ(r.push(first900, t += kMs, m), PushResult::kBadFragment);  // frag 5 > remaining 0

  // Foreign topic and wrong md5.
  for (const auto& d : fixture_datagrams("large_fragmented")) r.push(d, t += kMs, m);
  EXPECT_EQ(r.counters().unknown_topic, 60U);
  EXPECT_EQ(r.counters().dropped_rejected, 180U);
  auto wrong_md5 = heading_msg(20, 4);
  wrong_md5.md5[2] ^= 1;
  EXPECT_EQ(r.push(encode_message(wrong_md5)[0], t += kMs, m), PushResult::kBadType);
  auto wrong_type = heading_msg(21, 5);
  wrong_type.type = "robotcontrol/Other";
  EXPECT_EQ(r.push(encode_message(wrong_type)[0], t += kMs, m), PushResult::kBadType);
  EXPECT_EQ(r.counters().reassembled, 0U);
  // The good message still goes through.
  EXPECT_EQ(r.push(encode_message(heading_msg(22, 6))[0], t += kMs, m), PushResult::kComplete);
}

TEST(Reassembler, DamagedBz2AndBombs) {
  ReassemblerConfig cfg;
  cfg.max_message_bytes = 100000;
  Reassembler r(cfg);
  CompletedMessage m;
  TimeNs t = 0;
  auto dg = encode_message(heading_msg(0, 1, true));
  ASSERT_EQ(dg.size(), 1U);
  dg[0].back() ^= 0xFF;  // CRC/stream end damaged
  EXPECT_EQ(r.push(dg[0], t += kMs, m), PushResult::kBadPayload);
  OutgoingMessage bomb = big_msg(1, 2, 0);
  bomb.payload.assign(5'000'000, 0);
  bomb.compress_bz2 = true;
  const auto bomb_dg = encode_message(bomb);
  ASSERT_LT(bomb_dg.size(), 3U);  // tiny on the wire
  PushResult last = PushResult::kPending;
  for (const auto& d : bomb_dg) last = r.push(d, t += kMs, m);
  EXPECT_EQ(last, PushResult::kTooLarge);
  // An uncompressed message announcing more fragments than max_message_bytes allows.
  auto huge = encode_message(big_msg(2, 3, 2000))[0];
  huge[148] = 0xFF;
  huge[149] = 0x00;  // 255 data fragments = ~368 kB > 100 kB
  EXPECT_EQ(r.push(huge, t += kMs, m), PushResult::kTooLarge);
  EXPECT_EQ(r.counters().too_large, 2U);
  EXPECT_EQ(r.counters().bad_payload, 1U);
}

TEST(Reassembler, RepeatedCounterIsDropped) {
  Reassembler r({}, heading_only());
  CompletedMessage m;
  TimeNs t = 0;
  EXPECT_EQ(r.push(encode_message(heading_msg(0, 7))[0], t += 33 * kMs, m), PushResult::kComplete);
  // Same message resent under a new msg_id (the reference's resend timer does this).
  EXPECT_EQ(r.push(encode_message(heading_msg(1, 7))[0], t += 33 * kMs, m),
            PushResult::kRepeatedCounter);
  // Duplicated first packet of a completed single-fragment message.
  EXPECT_EQ(r.push(encode_message(heading_msg(0, 7))[0], t += kMs, m),
            PushResult::kDuplicateFragment);
  EXPECT_EQ(r.push(encode_message(heading_msg(2, 8))[0], t += 33 * kMs, m), PushResult::kComplete);
  EXPECT_EQ(r.push(encode_message(heading_msg(3, 6))[0], t += 33 * kMs, m),
            PushResult::kStaleCounter);
  EXPECT_EQ(r.counters().dropped_repeated_counter, 1U);
  EXPECT_EQ(r.counters().dropped_stale_counter, 1U);
  EXPECT_EQ(r.counters().dropped_duplicate, 1U);
  // The counter wraps at 2^16 without a restart.
  Reassembler w({}, heading_only());
  std::uint16_t id = 0;
  for (std::uint16_t c : {65534, 65535, 0, 1, 2}) {
    EXPECT_EQ(w.push(encode_message(heading_msg(id++, c))[0], t += 33 * kMs, m),
              PushResult::kComplete);
  }
  EXPECT_EQ(w.counters().counter_resets, 0U);
  EXPECT_EQ(w.counters().reassembled, 5U);
}

TEST(Reassembler, SenderRestartIsAcceptedNotDroppedForever) {
  Reassembler r({}, heading_only());
  CompletedMessage m;
  TimeNs t = 0;
  for (std::uint16_t c = 1; c <= 100; ++c) {
    ASSERT_EQ(r.push(encode_message(heading_msg(c, c))[0], t += 33 * kMs, m),
              PushResult::kComplete);
  }
  // Restart: msg_id and counter start over at once (far backwards).
  for (std::uint16_t c = 1; c <= 10; ++c) {
    EXPECT_EQ(r.push(encode_message(heading_msg(c - 1, c))[0], t += 33 * kMs, m),
              PushResult::kComplete)
        << c;
  }
  EXPECT_EQ(r.counters().counter_resets, 1U);
  // A restart to a counter only slightly behind (last 10, now 5): a few stale drops, then the
  // long silence rule or progress lets it through. Silence of 3 s first:
  t += 3000 * kMs;
  EXPECT_EQ(r.push(encode_message(heading_msg(500, 5))[0], t, m), PushResult::kComplete);
  EXPECT_EQ(r.counters().counter_resets, 2U);
  // Without silence, a restart slightly behind loses at most counter_stale_window messages.
  int dropped = 0;
  int accepted = 0;
  for (std::uint16_t c = 1; c <= 30; ++c) {
    const PushResult res = r.push(encode_message(heading_msg(1000 + c, c))[0], t += 33 * kMs, m);
    if (res == PushResult::kComplete) ++accepted;
    else ++dropped;
  }
  EXPECT_EQ(dropped, 5);  // counters 1..5 are at or behind the last accepted 5
  EXPECT_EQ(accepted, 25);
}

TEST(Reassembler, ReusedMsgIdStartsANewMessage) {
  Reassembler r;
  CompletedMessage m;
  TimeNs t = 0;
  // An incomplete big message under msg_id 0, then the sender restarts and reuses msg_id 0.
  const auto old_msg = encode_message(big_msg(0, 50, 4000));
  EXPECT_EQ(r.push(old_msg[0], t += kMs, m), PushResult::kPending);
  EXPECT_EQ(r.push(old_msg[1], t += kMs, m), PushResult::kPending);
  const auto fresh = encode_message(big_msg(0, 1, 3000));
  EXPECT_EQ(r.push(fresh[0], t += kMs, m), PushResult::kPending);
  EXPECT_EQ(r.counters().dropped_incomplete_evicted, 1U);
  EXPECT_EQ(r.push(fresh[1], t += kMs, m), PushResult::kPending);
  ASSERT_EQ(r.push(fresh[2], t += kMs, m), PushResult::kComplete);
  EXPECT_EQ(m.payload, big_msg(0, 1, 3000).payload);
  // A repeated first packet with the same topic and counter is a duplicate, not a new message.
  const auto dup = encode_message(big_msg(7, 2, 3000));
  EXPECT_EQ(r.push(dup[0], t += kMs, m), PushResult::kPending);
  EXPECT_EQ(r.push(dup[0], t += kMs, m), PushResult::kDuplicateFragment);
}

TEST(Reassembler, ConfigParse) {
  auto m = config::Map::load_string(
      "max_pending_messages: 8\nmax_message_bytes: 4096\ncounter_stale_window: 4\n"
      "counter_reset_gap_ms: 500\ncompleted_memory_ms: 100\n",
      "t.yaml");
  const ReassemblerConfig c = parse_reassembler_config(m);
  EXPECT_EQ(c.max_pending_messages, 8);
  EXPECT_EQ(c.max_message_bytes, 4096);
  EXPECT_EQ(c.counter_stale_window, 4);
  EXPECT_DOUBLE_EQ(c.counter_reset_gap_ms, 500.0);
  EXPECT_THROW(parse_reassembler_config(config::Map::load_string("max_pending_messages: 0\n",
                                                                 "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(parse_reassembler_config(config::Map::load_string("bogus: 1\n", "t.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace twinsight::net

namespace twinsight::net {
namespace {

// Seeded mutations of real datagrams: whatever arrives, push() returns a result, keeps at
// most 32 pending, and every datagram lands in exactly one outcome counter.
TEST(Reassembler, SurvivesMutatedDatagrams) {
  std::vector<std::vector<std::uint8_t>> seeds;
  for (const char* name : {"robot_heading_bz2", "large_fragmented_bz2", "large_fragmented"}) {
    auto d = testing::fixture_datagrams(name);
    seeds.insert(seeds.end(), d.begin(), d.begin() + 20);
  }
  std::mt19937 rng(4242);
  Reassembler r;
  TimeNs t = 0;
  for (int i = 0; i < 20000; ++i) {
    auto d = seeds[rng() % seeds.size()];
    const int op = static_cast<int>(rng() % 4);
    if (op == 0) {
      for (int k = 0; k < 4; ++k) d[rng() % d.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    } else if (op == 1) {
      d.resize(rng() % (d.size() + 1));
    } else if (op == 2) {
      d[0] = static_cast<std::uint8_t>(rng() % 6);  // frag_id
      d[1] = 0;
      d[2] = static_cast<std::uint8_t>(rng() % 40);  // msg_id
      d[3] = 0;
    } else if (d.size() > 150) {
      d[148] = static_cast<std::uint8_t>(rng());  // remaining_packets
      d[149] = static_cast<std::uint8_t>(rng());
    }
    CompletedMessage m;
    r.push(d, t += kMs, m);
    ASSERT_LE(r.pending(), 32U);
  }
  const ReassemblerCounters& c = r.counters();
  EXPECT_EQ(c.datagrams, 20000U);
  EXPECT_EQ(c.fragments_stored + c.reassembled + c.bad_header + c.unknown_topic + c.bad_type +
                c.dropped_duplicate + c.dropped_rejected + c.bad_fragment + c.too_large +
                c.bad_payload + c.dropped_repeated_counter + c.dropped_stale_counter,
            c.datagrams);
}

}  // namespace
}  // namespace twinsight::net
