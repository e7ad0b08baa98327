// libFuzzer target: the observer-state datagram "TWOS" (net/observer_datagram.hpp).
//
// Input = one datagram. Checked on every input:
//   - decode_observer_datagram() never crashes; on any result but kOk it leaves `out` alone and
//     names the failing field;
//   - it accepts only datagrams with the magic, version 1, known flags, a length equal to the
//     size and to what the flags imply, and a matching CRC-32; every accepted value is finite
//     and within its documented range;
//   - an accepted datagram re-encodes to exactly the input bytes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "fuzz_check.hpp"
#include "twinsight/core/angle.hpp"
#include "twinsight/net/nimbro_packet.hpp"
#include "twinsight/net/observer_datagram.hpp"

namespace net = twinsight::net;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  net::ObserverDatagram d;
  d.seq = 0xDEADBEEF;  // sentinel
  const net::ObserverDecodeError e = net::decode_observer_datagram(in, d);
  FUZZ_CHECK(net::to_string(e.result) != nullptr && e.field != nullptr);
  FUZZ_CHECK(!e.describe().empty());
  if (e.result != net::ObserverDatagramResult::kOk) {
    FUZZ_CHECK(d.seq == 0xDEADBEEF);
    FUZZ_CHECK(std::strlen(e.field) > 0);
    return 0;
  }
  FUZZ_CHECK(size >= net::kObserverMinBytes && size <= net::kObserverMaxBytes);
  FUZZ_CHECK(std::memcmp(data, net::kObserverMagic, 4) == 0 && data[4] == 1);
  FUZZ_CHECK(net::load_u16_le(data + 6) == size);
  FUZZ_CHECK(net::load_u32_le(data + size - 4) == net::crc32_ieee(in.first(size - 4)));
  for (double a : {d.head_pan_rad, d.head_tilt_rad, d.trunk_pitch_rad, d.trunk_roll_rad,
                   d.field_theta_rad}) {
    FUZZ_CHECK(std::isfinite(a) && std::abs(a) <= twinsight::kTwoPi);
  }
  FUZZ_CHECK(std::abs(d.field_x_m) <= 100.0 && std::abs(d.field_y_m) <= 100.0);
  FUZZ_CHECK(d.field_cov[0] >= 0.0 && d.field_cov[3] >= 0.0 && d.field_cov[5] >= 0.0);
  FUZZ_CHECK(!d.has_field_cov || d.has_field_pose);
  FUZZ_CHECK(d.stamp_ns >= 0);
  const std::vector<std::uint8_t> again = net::encode_observer_datagram(d);
  FUZZ_CHECK(again == std::vector<std::uint8_t>(in.begin(), in.end()));
  return 0;
}
