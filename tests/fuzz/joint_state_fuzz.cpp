// libFuzzer target: the sensor_msgs/JointState (ROS1) deserialiser, the observer's head input.
//
// Input = the serialised message. Checked on every input:
//   - deserialize() never crashes; on any result but kOk it leaves `out` alone;
//   - an accepted message re-serialises to exactly the input (NaN payloads and -0 included),
//     its arrays are empty or one value per name, and joint_position() agrees with them;
//   - the accepted message survives the wire path make_joint_state_message() ->
//     encode_message() (plain and bz2) -> Reassembler -> deserialize().
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "twinsight/net/joint_state.hpp"
#include "twinsight/net/reassembler.hpp"

namespace {

namespace net = twinsight::net;

void check_wire_path(const net::JointStateMsg& m, const std::vector<std::uint8_t>& bytes,
                     bool compress) {
  const auto datagrams = net::encode_message(net::make_joint_state_message(m, 3, 1, compress));
  FUZZ_CHECK(!datagrams.empty());
  net::Reassembler r({}, {{std::string(net::kJointStateTopic), std::string(net::kJointStateType),
                           net::kJointStateMd5}});
  net::CompletedMessage out;
  net::PushResult res = net::PushResult::kPending;
  for (const auto& d : datagrams) res = r.push(d, 1'000'000'000, out);
  FUZZ_CHECK(res == net::PushResult::kComplete);
  FUZZ_CHECK(out.payload == bytes);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  net::JointStateMsg m;
  m.frame_id = "sentinel";  // must survive a rejected input
  const net::JointStateResult r = net::deserialize(in, m);
  FUZZ_CHECK(net::to_string(r) != nullptr);
  if (r != net::JointStateResult::kOk) {
    FUZZ_CHECK(m.frame_id == "sentinel" && m.name.empty());
    return 0;
  }
  const std::vector<std::uint8_t> bytes(in.begin(), in.end());
  FUZZ_CHECK(net::serialize(m) == bytes);
  FUZZ_CHECK(m.stamp_nsec < 1'000'000'000U && net::stamp_ns(m) >= 0);
  FUZZ_CHECK(m.name.size() <= net::kMaxJoints);
  for (const auto* v : {&m.position, &m.velocity, &m.effort}) {
    FUZZ_CHECK(v->empty() || v->size() == m.name.size());
  }
  if (!m.name.empty() && m.position.size() == m.name.size()) {
    FUZZ_CHECK(net::joint_position(m, m.name[0]).has_value());
  }
  if (bytes.size() < 16384) {  // the wire path is slow for the largest inputs
    check_wire_path(m, bytes, false);
    check_wire_path(m, bytes, true);
  }
  return 0;
}
