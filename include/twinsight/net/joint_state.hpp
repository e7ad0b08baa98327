// The observer's head joints: ROS1 sensor_msgs/JointState over the NimbRo topic transport
// (docs/observer_state.md). ROS1 serialisation, little-endian, strings and arrays prefixed by a
// u32 length (element count for arrays):
//   header: seq u32 | stamp.sec u32 | stamp.nsec u32 | frame_id string
//   name string[] | position float64[] | velocity float64[] | effort float64[]
// ROS allows position, velocity and effort to be empty; a non-empty one has one value per
// name. Plain data and pure functions; thread-safe. Parsing never throws (but std::bad_alloc).
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/net/nimbro_packet.hpp"

namespace twinsight::net {

constexpr std::string_view kJointStateTopic = "/joint_states";
constexpr std::string_view kJointStateType = "sensor_msgs/JointState";
constexpr std::string_view kJointStateMd5Hex = "3066dcd76a6cfaef579bd0f34173e9fd";
constexpr Md5Words kJointStateMd5 = {0x3066dcd7U, 0x6a6cfaefU, 0x579bd0f3U, 0x4173e9fdU};
/// Bounds of what we accept (a humanoid has a few dozen joints).
constexpr std::size_t kMaxJoints = 256;
constexpr std::size_t kMaxJointStringBytes = 256;

struct JointStateMsg {
  std::uint32_t seq = 0;
  std::uint32_t stamp_sec = 0;   ///< Sender clock (ros::Time), seconds.
  std::uint32_t stamp_nsec = 0;  ///< < 1e9.
  std::string frame_id;
  std::vector<std::string> name;
  std::vector<double> position;  ///< Radians (revolute joints); empty or one per name.
  std::vector<double> velocity;  ///< rad/s; empty or one per name.
  std::vector<double> effort;    ///< N m; empty or one per name.

  friend bool operator==(const JointStateMsg&, const JointStateMsg&) = default;
};

enum class JointStateResult : std::uint8_t {
  kOk,
  kTruncated,      ///< A length or value runs past the end of the payload.
  kTrailingBytes,  ///< Bytes left after the effort array.
  kBadStamp,       ///< stamp.nsec >= 1e9.
  kTooLarge,       ///< More than kMaxJoints elements or a string over kMaxJointStringBytes.
  kSizeMismatch,   ///< A non-empty position/velocity/effort whose size is not name's.
};

const char* to_string(JointStateResult r);

/// The ROS1 serialisation of `m`.
std::vector<std::uint8_t> serialize(const JointStateMsg& m);
/// Parses `bytes`; on a result other than kOk `out` is left alone.
JointStateResult deserialize(std::span<const std::uint8_t> bytes, JointStateMsg& out);

/// The message as the motion stack's udp_sender sends it: topic, type, md5 filled in.
OutgoingMessage make_joint_state_message(const JointStateMsg& m, std::uint16_t msg_id,
                                         std::uint16_t topic_msg_counter,
                                         bool compress_bz2 = false);

/// Position of the joint called `joint`; nullopt when absent or position is empty.
std::optional<double> joint_position(const JointStateMsg& m, std::string_view joint);

/// The stamp as nanoseconds on the sender's clock.
inline TimeNs stamp_ns(const JointStateMsg& m) {
  return static_cast<TimeNs>(m.stamp_sec) * 1'000'000'000 + static_cast<TimeNs>(m.stamp_nsec);
}

}  // namespace twinsight::net
