// JointState over NimbRo: the real udp_sender's captures (tests/data/nimbro/joint_state_*),
// reassembled and decoded, every field checked against what was published.
#include "twinsight/net/joint_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "net/fixtures.hpp"
#include "twinsight/net/reassembler.hpp"

namespace twinsight::net {
namespace {

std::vector<nlohmann::json> published(const std::string& name) {
  std::ifstream in(testing::nimbro_fixture(name + ".published.jsonl"));
  std::vector<nlohmann::json> out;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

/// Decodes every datagram of NAME through a Reassembler that accepts JointState only.
std::vector<JointStateMsg> decode_capture(const std::string& name) {
  Reassembler r({}, {{std::string(kJointStateTopic), std::string(kJointStateType),
                      kJointStateMd5}});
  std::vector<JointStateMsg> msgs;
  TimeNs t = 0;
  for (const auto& d : testing::fixture_datagrams(name)) {
    CompletedMessage m;
    t += 33'000'000;
    const PushResult res = r.push(d, t, m);
    EXPECT_EQ(res, PushResult::kComplete) << name << " datagram " << msgs.size();
    if (res != PushResult::kComplete) continue;
    EXPECT_EQ(m.topic, kJointStateTopic);
    EXPECT_EQ(m.type, kJointStateType);
    JointStateMsg js;
    EXPECT_EQ(deserialize(m.payload, js), JointStateResult::kOk) << name;
    msgs.push_back(js);
  }
  return msgs;
}

void expect_matches(const JointStateMsg& m, const nlohmann::json& p) {
  EXPECT_EQ(m.seq, p["seq"].get<std::uint32_t>());
  EXPECT_EQ(m.stamp_sec, p["stamp_sec"].get<std::uint32_t>());
  EXPECT_EQ(m.stamp_nsec, p["stamp_nsec"].get<std::uint32_t>());
  EXPECT_EQ(m.frame_id, p["frame_id"].get<std::string>());
  EXPECT_EQ(m.name, p["name"].get<std::vector<std::string>>());
  // float64 values exactly as published (Python's repr round-trips, so == holds).
  EXPECT_EQ(m.position, p["position"].get<std::vector<double>>());
  EXPECT_EQ(m.velocity, p["velocity"].get<std::vector<double>>());
  EXPECT_EQ(m.effort, p["effort"].get<std::vector<double>>());
  EXPECT_EQ(serialize(m).size(), p["serialized_len"].get<std::size_t>());
}

struct Capture {
  const char* name;
  std::size_t messages;
  std::size_t joints;
};

class JointStateCapture : public ::testing::TestWithParam<Capture> {};

TEST_P(JointStateCapture, EveryMessageDecodesToThePublishedValues) {
  const Capture c = GetParam();
  const std::vector<JointStateMsg> msgs = decode_capture(c.name);
  const std::vector<nlohmann::json> pub = published(c.name);
  ASSERT_EQ(pub.size(), c.messages);
  ASSERT_EQ(msgs.size(), c.messages);
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    SCOPED_TRACE(std::string(c.name) + " message " + std::to_string(i));
    EXPECT_EQ(pub[i]["md5"].get<std::string>(), kJointStateMd5Hex);
    EXPECT_EQ(msgs[i].name.size(), c.joints);
    expect_matches(msgs[i], pub[i]);
    const auto pan = joint_position(msgs[i], "neck_yaw");
    const auto tilt = joint_position(msgs[i], "head_pitch");
    ASSERT_TRUE(pan && tilt);
    const std::vector<std::string> names = pub[i]["name"];
    const std::vector<double> pos = pub[i]["position"];
    EXPECT_EQ(*pan, pos[static_cast<std::size_t>(
                        std::find(names.begin(), names.end(), "neck_yaw") - names.begin())]);
    EXPECT_EQ(*tilt, pos[static_cast<std::size_t>(
                         std::find(names.begin(), names.end(), "head_pitch") - names.begin())]);
  }
}

INSTANTIATE_TEST_SUITE_P(RealSender, JointStateCapture,
                         ::testing::Values(Capture{"joint_state_plain", 150, 2},
                                           Capture{"joint_state_bz2", 150, 2},
                                           Capture{"joint_state_full", 30, 20}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(JointState, SerializeReproducesThePublishedBytes) {
  for (const char* name : {"joint_state_plain", "joint_state_full"}) {
    const auto bytes = testing::fixture_published(name);
    for (const auto& b : bytes) {
      JointStateMsg m;
      ASSERT_EQ(deserialize(b, m), JointStateResult::kOk);
      EXPECT_EQ(serialize(m), b) << name;
    }
  }
}

TEST(JointState, Md5WordsAreTheWireBytes) {
  EXPECT_EQ(md5_from_hex(kJointStateMd5Hex), kJointStateMd5);
  // The first datagram's md5 bytes are d7dc6630 effa6c6a f3d09b57 fde97341.
  const auto d = testing::fixture_datagrams("joint_state_plain").front();
  PacketView v;
  ASSERT_EQ(parse_packet(d, v), PacketResult::kOk);
  EXPECT_EQ(v.md5, kJointStateMd5);
}

TEST(JointState, OurEncoderMatchesTheRealSendersDatagrams) {
  const auto datagrams = testing::fixture_datagrams("joint_state_plain");
  const auto payloads = testing::fixture_published("joint_state_plain");
  for (std::size_t i = 0; i < 5; ++i) {
    JointStateMsg m;
    ASSERT_EQ(deserialize(payloads[i], m), JointStateResult::kOk);
    const auto out = encode_message(make_joint_state_message(
        m, static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(i + 1), false));
    ASSERT_EQ(out.size(), 1U);
    EXPECT_EQ(out[0], datagrams[i]) << i;
  }
}

TEST(JointState, MalformedPayloadsAreRejectedWithTheirReason) {
  const auto good = testing::fixture_published("joint_state_plain").front();
  JointStateMsg m;
  ASSERT_EQ(deserialize(good, m), JointStateResult::kOk);
  const JointStateMsg before = m;
  for (std::size_t n = 0; n < good.size(); ++n) {  // every truncation
    const std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<long>(n));
    EXPECT_EQ(deserialize(cut, m), JointStateResult::kTruncated) << n;
  }
  auto longer = good;
  longer.push_back(0);
  EXPECT_EQ(deserialize(longer, m), JointStateResult::kTrailingBytes);
  auto bad_stamp = good;
  store_u32_le(bad_stamp.data() + 8, 1'000'000'000U);
  EXPECT_EQ(deserialize(bad_stamp, m), JointStateResult::kBadStamp);
  auto huge = good;
  store_u32_le(huge.data() + 12, 0xFFFFFFF0U);  // frame_id length
  EXPECT_EQ(deserialize(huge, m), JointStateResult::kTooLarge);
  JointStateMsg mismatch = before;
  mismatch.position.pop_back();
  EXPECT_EQ(deserialize(serialize(mismatch), m), JointStateResult::kSizeMismatch);
  EXPECT_EQ(m, before);  // never written on failure
  EXPECT_STREQ(to_string(JointStateResult::kSizeMismatch), "size_mismatch");
}

TEST(JointState, EmptyArraysAreValidAndJointLookupNeedsPositions) {
  JointStateMsg m;
  m.name = {"neck_yaw"};
  JointStateMsg back;
  ASSERT_EQ(deserialize(serialize(m), back), JointStateResult::kOk);
  EXPECT_EQ(back, m);
  EXPECT_FALSE(joint_position(back, "neck_yaw"));
  m.position = {0.25};
  EXPECT_EQ(joint_position(m, "neck_yaw"), 0.25);
  EXPECT_FALSE(joint_position(m, "head_pitch"));
}

}  // namespace
}  // namespace twinsight::net
