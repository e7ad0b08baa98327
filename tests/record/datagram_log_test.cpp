#include "twinsight/record/datagram_log.hpp"

#include <gtest/gtest.h>

#include "net/fixtures.hpp"

namespace twinsight::record {
namespace {

using net::testing::scratch_file;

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
  const net::CaptureFile cap =
      net::read_capture_file(scratch_file("datagram_log_test_nimbro.jsonl", line + "\n"));
  ASSERT_EQ(cap.datagrams.size(), 1U);
  EXPECT_EQ(cap.skipped_lines, 0);
  EXPECT_EQ(cap.datagrams[0].bytes, bytes);
  EXPECT_EQ(cap.datagrams[0].t_recv_s, 1234.567890123);
  EXPECT_EQ(cap.datagrams[0].src_port, 17101);
}

TEST(DatagramLog, MalformedLinesAreRejected) {
  EXPECT_FALSE(parse_datagram_line("").has_value());
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": 5})").has_value());
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": 5, "hex": "abc"})").has_value());
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": x5, "hex": "ab"})").has_value());
  const auto unknown = parse_datagram_line(R"({"t_recv_ns": 5, "hex": "ab"})");
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->robot_id, -1);
  std::string error;
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": 5, "hex": "ab", "robot": "2"})", &error));
  EXPECT_EQ(error, R"(field "robot": "2" is not an integer)");
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": 5.5, "hex": "ab"})", &error));
  EXPECT_EQ(error, R"(field "t_recv_ns": 5.5 is not an integer)");
  EXPECT_FALSE(parse_datagram_line(R"({"t_recv_ns": 5})", &error));
  EXPECT_EQ(error, R"(field "hex": missing (a string of hex digit pairs))");
}

// A bad line is counted and named (file, line, field); the lines around it are read.
TEST(DatagramLog, ReadingCountsAndNamesBadLines) {
  const std::string path = scratch_file("datagram_log_test_bad.jsonl",
                                        "{\"t_recv_ns\": 1, \"hex\": \"00\"}\n"
                                        "\n"
                                        "{\"t_recv_ns\": 2, \"hex\": \"0g\"}\n"
                                        "[1, 2]\n"
                                        "{\"t_recv_ns\": 3, \"hex\": \"ff\"}\n");
  const DatagramLog log = read_datagram_log(path);
  ASSERT_EQ(log.datagrams.size(), 2U);
  EXPECT_EQ(log.datagrams[1].recv_ns, 3);
  EXPECT_EQ(log.bad_lines, 2);
  ASSERT_EQ(log.errors.messages.size(), 2U);
  EXPECT_EQ(log.errors.messages[0],
            path + R"(:3: field "hex": "0g" is not a string of hex digit pairs)");
  EXPECT_EQ(log.errors.messages[1], path + ":4: not a JSON object");
  EXPECT_THROW(read_datagram_log(path + ".absent"), std::runtime_error);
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
