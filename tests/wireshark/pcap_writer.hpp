// Writes classic libpcap files (LINKTYPE_ETHERNET) of UDP/IPv4 datagrams, for the
// dissector tests: global header, then per datagram a record header and
// Ethernet II + IPv4 (checksummed, DF, no options) + UDP (checksum 0 = none) framing.
#pragma once
#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace twinsight::test {

struct UdpEndpoint {
  std::array<std::uint8_t, 4> ip{};
  std::uint16_t port = 0;
};

class PcapWriter {
 public:
  explicit PcapWriter(const std::string& path) : out_(path, std::ios::binary) {
    if (!out_) throw std::runtime_error("cannot write " + path);
    put32(0xa1b2c3d4U);  // magic, microsecond stamps, our byte order
    put16(2);
    put16(4);
    put32(0);      // thiszone
    put32(0);      // sigfigs
    put32(65535);  // snaplen
    put32(1);      // LINKTYPE_ETHERNET
  }

  void add_udp(std::uint32_t ts_sec, std::uint32_t ts_usec, const UdpEndpoint& src,
               const UdpEndpoint& dst, const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> f;
    const bool multicast = dst.ip[0] >= 224 && dst.ip[0] <= 239;
    const std::array<std::uint8_t, 6> dmac =
        multicast ? std::array<std::uint8_t, 6>{0x01, 0x00, 0x5e,
                                                static_cast<std::uint8_t>(dst.ip[1] & 0x7f),
                                                dst.ip[2], dst.ip[3]}
                  : std::array<std::uint8_t, 6>{0x02, 0, 0, dst.ip[1], dst.ip[2], dst.ip[3]};
    f.insert(f.end(), dmac.begin(), dmac.end());
    for (std::uint8_t b : {0x02, 0x00, 0x00, static_cast<int>(src.ip[1]),
                           static_cast<int>(src.ip[2]), static_cast<int>(src.ip[3])}) {
      f.push_back(b);
    }
    f.push_back(0x08);  // IPv4
    f.push_back(0x00);
    const std::size_t ip_at = f.size();
    const std::size_t total = 20 + 8 + payload.size();
    be16(f, 0x4500);  // version 4, IHL 5, DSCP 0
    be16(f, static_cast<std::uint16_t>(total));
    be16(f, id_++);
    be16(f, 0x4000);  // DF
    f.push_back(multicast ? 1 : 64);  // TTL
    f.push_back(17);                  // UDP
    be16(f, 0);                       // checksum, below
    f.insert(f.end(), src.ip.begin(), src.ip.end());
    f.insert(f.end(), dst.ip.begin(), dst.ip.end());
    std::uint32_t sum = 0;
    for (std::size_t i = 0; i < 20; i += 2) {
      sum += static_cast<std::uint32_t>(f[ip_at + i] << 8 | f[ip_at + i + 1]);
    }
    while (sum >> 16) sum = (sum & 0xffff) + (sum >> 16);
    const auto csum = static_cast<std::uint16_t>(~sum);
    f[ip_at + 10] = static_cast<std::uint8_t>(csum >> 8);
    f[ip_at + 11] = static_cast<std::uint8_t>(csum);
    be16(f, src.port);
    be16(f, dst.port);
    be16(f, static_cast<std::uint16_t>(8 + payload.size()));
    be16(f, 0);
    f.insert(f.end(), payload.begin(), payload.end());
    put32(ts_sec);
    put32(ts_usec);
    put32(static_cast<std::uint32_t>(f.size()));
    put32(static_cast<std::uint32_t>(f.size()));
    out_.write(reinterpret_cast<const char*>(f.data()), static_cast<std::streamsize>(f.size()));
  }

  void close() { out_.close(); }

 private:
  static void be16(std::vector<std::uint8_t>& f, std::uint16_t v) {
    f.push_back(static_cast<std::uint8_t>(v >> 8));
    f.push_back(static_cast<std::uint8_t>(v));
  }
  void put16(std::uint16_t v) { out_.write(reinterpret_cast<const char*>(&v), 2); }
  void put32(std::uint32_t v) { out_.write(reinterpret_cast<const char*>(&v), 4); }

  std::ofstream out_;
  std::uint16_t id_ = 1;
};

}  // namespace twinsight::test
