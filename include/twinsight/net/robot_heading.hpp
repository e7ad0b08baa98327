// The robots' heading broadcast: ROS1 message robotcontrol/RobotHeading on
// /robotmodel/robot_heading (docs/nimbro.md). ROS1 serialisation, little-endian, 48 bytes:
//   0 stamp.sec u32 | 4 stamp.nsec u32 | 8 heading f32 | 12 orientationPR x,y,z,w f64[4]
//   | 44 FYawPR f32
// Plain data and pure functions; thread-safe.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/net/nimbro_packet.hpp"

namespace twinsight::net {

constexpr std::string_view kRobotHeadingTopic = "/robotmodel/robot_heading";
constexpr std::string_view kRobotHeadingType = "robotcontrol/RobotHeading";
constexpr std::string_view kRobotHeadingMd5Hex = "03498d775622aafa1a40a02da1ef7cc8";
constexpr Md5Words kRobotHeadingMd5 = {0x03498d77U, 0x5622aafaU, 0x1a40a02dU, 0xa1ef7cc8U};
constexpr std::size_t kRobotHeadingBytes = 48;

struct RobotHeadingMsg {
  std::uint32_t stamp_sec = 0;   ///< Sender clock (ros::Time), seconds.
  std::uint32_t stamp_nsec = 0;  ///< Sender clock, nanoseconds part, < 1e9 when valid.
  float heading = 0.0F;          ///< Absolute heading, radians (field frame).
  double orientation_pr[4] = {0.0, 0.0, 0.0, 1.0};  ///< Quaternion x, y, z, w.
  float fyaw_pr = 0.0F;          ///< Fused yaw, radians.
};

enum class RobotHeadingResult : std::uint8_t {
  kOk,
  kWrongSize,  ///< Not exactly 48 bytes.
  kBadStamp,   ///< stamp_nsec >= 1e9.
};

const char* to_string(RobotHeadingResult r);

/// The 48-byte ROS1 serialisation.
std::vector<std::uint8_t> serialize(const RobotHeadingMsg& m);
RobotHeadingResult deserialize(std::span<const std::uint8_t> bytes, RobotHeadingMsg& out);

/// The broadcast as a robot sends it (30 Hz, bz2 by default): topic, type, md5 filled in.
/// Pass the result to encode_message().
OutgoingMessage make_robot_heading_message(const RobotHeadingMsg& m, std::uint16_t msg_id,
                                           std::uint16_t topic_msg_counter,
                                           bool compress_bz2 = true);

/// The stamp as nanoseconds on the sender's clock.
inline TimeNs stamp_ns(const RobotHeadingMsg& m) {
  return static_cast<TimeNs>(m.stamp_sec) * 1'000'000'000 + static_cast<TimeNs>(m.stamp_nsec);
}

}  // namespace twinsight::net
