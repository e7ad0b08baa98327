#include "twinsight/net/robot_heading.hpp"

#include <bit>
#include <string>

namespace twinsight::net {

const char* to_string(RobotHeadingResult r) {
  switch (r) {
    case RobotHeadingResult::kOk: return "ok";
    case RobotHeadingResult::kWrongSize: return "wrong_size";
    case RobotHeadingResult::kBadStamp: return "bad_stamp";
  }
  return "unknown";
}

std::vector<std::uint8_t> serialize(const RobotHeadingMsg& m) {
  std::vector<std::uint8_t> b(kRobotHeadingBytes);
  store_u32_le(b.data(), m.stamp_sec);
  store_u32_le(b.data() + 4, m.stamp_nsec);
  store_u32_le(b.data() + 8, std::bit_cast<std::uint32_t>(m.heading));
  for (int i = 0; i < 4; ++i) {
    store_u64_le(b.data() + 12 + 8 * i, std::bit_cast<std::uint64_t>(m.orientation_pr[i]));
  }
  store_u32_le(b.data() + 44, std::bit_cast<std::uint32_t>(m.fyaw_pr));
  return b;
}

RobotHeadingResult deserialize(std::span<const std::uint8_t> b, RobotHeadingMsg& out) {
  if (b.size() != kRobotHeadingBytes) return RobotHeadingResult::kWrongSize;
  RobotHeadingMsg m;
  m.stamp_sec = load_u32_le(b.data());
  m.stamp_nsec = load_u32_le(b.data() + 4);
  m.heading = std::bit_cast<float>(load_u32_le(b.data() + 8));
  for (int i = 0; i < 4; ++i) {
    m.orientation_pr[i] = std::bit_cast<double>(load_u64_le(b.data() + 12 + 8 * i));
  }
  m.fyaw_pr = std::bit_cast<float>(load_u32_le(b.data() + 44));
  if (m.stamp_nsec >= 1'000'000'000U) return RobotHeadingResult::kBadStamp;
  out = m;
  return RobotHeadingResult::kOk;
}

OutgoingMessage make_robot_heading_message(const RobotHeadingMsg& m, std::uint16_t msg_id,
                                           std::uint16_t topic_msg_counter, bool compress_bz2) {
  OutgoingMessage o;
  o.topic = std::string(kRobotHeadingTopic);
  o.type = std::string(kRobotHeadingType);
  o.md5 = kRobotHeadingMd5;
  o.msg_id = msg_id;
  o.topic_msg_counter = topic_msg_counter;
  o.compress_bz2 = compress_bz2;
  o.payload = serialize(m);
  return o;
}

}  // namespace twinsight::net
