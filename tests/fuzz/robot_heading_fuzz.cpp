// libFuzzer target: the RobotHeading (robotcontrol/RobotHeading, 48-byte ROS1) deserialiser.
//
// Input = the serialised message. Checked on every input:
//   - deserialize() never crashes; it accepts exactly the 48-byte inputs with stamp_nsec < 1e9
//     and leaves `out` alone otherwise;
//   - serialize(deserialize(x)) == x, bit for bit (NaN payloads and -0 included);
//   - the accepted message survives the whole wire path: make_robot_heading_message() ->
//     encode_message() (plain and bz2) -> Reassembler -> deserialize() gives the same bytes.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz_check.hpp"
#include "twinsight/net/nimbro_packet.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace {

namespace net = twinsight::net;

void check_wire_path(const net::RobotHeadingMsg& m, const std::vector<std::uint8_t>& bytes,
                     bool compress) {
  const net::OutgoingMessage o = net::make_robot_heading_message(m, 7, 1, compress);
  const std::vector<std::vector<std::uint8_t>> datagrams = net::encode_message(o);
  FUZZ_CHECK(datagrams.size() == 1);  // 48 bytes (or its bz2 stream) fit one first packet
  net::Reassembler r({}, {{std::string(net::kRobotHeadingTopic),
                           std::string(net::kRobotHeadingType), net::kRobotHeadingMd5}});
  net::CompletedMessage out;
  FUZZ_CHECK(r.push(datagrams[0], 1'000'000'000, out) == net::PushResult::kComplete);
  FUZZ_CHECK(out.payload == bytes);
  net::RobotHeadingMsg back;
  FUZZ_CHECK(net::deserialize(out.payload, back) == net::RobotHeadingResult::kOk);
  FUZZ_CHECK(net::serialize(back) == bytes);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  net::RobotHeadingMsg m;
  m.stamp_sec = 0xDEADBEEF;  // sentinel: must survive a rejected input
  const net::RobotHeadingResult r = net::deserialize(in, m);
  FUZZ_CHECK(net::to_string(r) != nullptr);
  if (size != net::kRobotHeadingBytes) {
    FUZZ_CHECK(r == net::RobotHeadingResult::kWrongSize);
  } else {
    const bool nsec_ok = net::load_u32_le(data + 4) < 1'000'000'000U;
    FUZZ_CHECK(r == (nsec_ok ? net::RobotHeadingResult::kOk : net::RobotHeadingResult::kBadStamp));
  }
  if (r != net::RobotHeadingResult::kOk) {
    FUZZ_CHECK(m.stamp_sec == 0xDEADBEEF);
    return 0;
  }
  const std::vector<std::uint8_t> bytes(in.begin(), in.end());
  FUZZ_CHECK(net::serialize(m) == bytes);
  FUZZ_CHECK(net::stamp_ns(m) >= 0);
  check_wire_path(m, bytes, false);
  check_wire_path(m, bytes, true);
  return 0;
}
