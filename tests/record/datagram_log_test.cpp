#include "twinsight/record/datagram_log.hpp"

#include <gtest/gtest.h>

#include "net/fixtures.hpp"

namespace twinsight::record {
namespace {

TEST(DatagramLog, LineRoundTripsAndNimbroDumpFieldsArePresent) {
  const std::vector<std::uint8_t> bytes = {0x00, 0x01, 0xab, 0xff};
  const std::string line = format_datagram_line(1'234'567'890'123, "127.0.0.1", 17101, 2, bytes);
  const auto r = parse_datagram_line(line);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->recv_ns, 1'234'567'890'123);
  EXPECT_EQ(r->src_address, "127.0.0.1");
  EXPECT_EQ(r->src_port, 17101);
  EXPECT_EQ(r->robot_id, 2);
  EXPECT_EQ(r->bytes, bytes);
  // The NimbRo capture reader (twinsight nimbro-dump) reads the same line.
  EXPECT_EQ(net::json_field(line, "hex").value(), "0001abff");
  EXPECT_EQ(net::json_field(line, "t_recv").value(), "1234.567890123");
}

TEST(DatagramLog, MalformedLinesAreRejected) {
  EXPECT_FALSE(parse_datagram_line("").has_value());
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": 5})").has_value());
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": 5, "hex": "abc"})").has_value());
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": x5, "hex": "ab"})").has_value());
  const auto unknown = parse_datagram_line(R"({"t_recv_ns": 5, "hex": "ab"})");
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->robot_id, -1);
}

// The reference sender's captures decode through the real reassembler into its headings.
TEST(DatagramLog, DecodesTheReferenceCapturesIntoTheirHeadings) {
  for (const char* name : {"robot_heading_plain", "robot_heading_bz2"}) {
    const auto dgs = net::testing::fixture_datagrams(name);
    std::vector<DatagramRecord> log;
    for (std::size_t i = 0; i < dgs.size(); ++i) {
      log.push_back({static_cast<TimeNs>(1'000'000'000 + 33'000'000 * i), "127.0.0.1", 40000, 7,
                     dgs[i]});
    }
    log.push_back({5'000'000'000, "10.0.0.9", 1, -1, dgs[0]});  // unknown sender
    DecodeCounters c;
    const auto headings = decode_datagrams(log, {}, &c);
    ASSERT_EQ(headings.size(), 150U) << name;
    EXPECT_EQ(c.datagrams, 151);
    EXPECT_EQ(c.unknown_sender, 1);
    EXPECT_EQ(c.messages, 150);
    EXPECT_EQ(c.dropped + c.bad_message, 0);
    for (std::size_t i = 0; i < headings.size(); ++i) {
      EXPECT_EQ(headings[i].robot_id, 7);
      EXPECT_EQ(headings[i].recv_stamp_ns, log[i].recv_ns);
      EXPECT_EQ(headings[i].heading_rad, static_cast<double>(static_cast<float>(0.01 * i)));
      EXPECT_EQ(headings[i].sender_stamp_ns, 1'700'000'000'000'000'000LL +
                                                 static_cast<TimeNs>(i / 30) * 1'000'000'000LL +
                                                 static_cast<TimeNs>(i % 30) * 33'333'333LL);
    }
  }
}

TEST(DatagramLog, FragmentedMessagesCompleteAtTheirLastDatagram) {
  // A foreign topic is dropped by the RobotHeading-only reassembler, never mistaken for one.
  const auto dgs = net::testing::fixture_datagrams("large_fragmented");
  std::vector<DatagramRecord> log;
  for (std::size_t i = 0; i < dgs.size(); ++i) {
    log.push_back({static_cast<TimeNs>(i + 1), "127.0.0.1", 40000, 1, dgs[i]});
  }
  DecodeCounters c;
  EXPECT_TRUE(decode_datagrams(log, {}, &c).empty());
  EXPECT_EQ(c.datagrams, static_cast<int>(dgs.size()));
  EXPECT_GT(c.dropped, 0);
}

}  // namespace
}  // namespace twinsight::record
