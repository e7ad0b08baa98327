#include "twinsight/net/capture.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "net/fixtures.hpp"

namespace twinsight::net {
namespace {

using testing::scratch_file;

TEST(Capture, ReadsTheReferenceCaptures) {
  for (const testing::FixtureInfo& f : testing::all_fixtures()) {
    const CaptureFile cap =
        read_capture_file(testing::nimbro_fixture(std::string(f.name) + ".jsonl"));
    EXPECT_EQ(cap.datagrams.size(), f.datagrams) << f.name;
    EXPECT_EQ(cap.skipped_lines, 0) << f.name;
    EXPECT_EQ(testing::fixture_published(f.name).size(), f.messages) << f.name;
  }
}

TEST(Capture, BadLinesAreCountedAndNamedNeverThrown) {
  const std::string path =
      scratch_file("capture_test_bad.jsonl", R"({"t_recv": 1.5, "src_port": 7, "hex": "0a0B"})"
                                             "\n{\"hex\": \"0a\"\n"
                                             R"({"t_recv": "1.5", "hex": "00"})"
                                             "\n \t\r\n"
                                             R"({"src_port": 70000, "hex": "00"})"
                                             "\n"
                                             R"({"hex": "ff"})"
                                             "\n");
  const CaptureFile cap = read_capture_file(path);
  ASSERT_EQ(cap.datagrams.size(), 2U);
  EXPECT_EQ(cap.datagrams[0].line, 1);
  EXPECT_EQ(cap.datagrams[0].t_recv_s, 1.5);
  EXPECT_EQ(cap.datagrams[0].src_port, 7);
  EXPECT_EQ(cap.datagrams[0].bytes, (std::vector<std::uint8_t>{0x0a, 0x0b}));
  EXPECT_EQ(cap.datagrams[1].line, 6);
  EXPECT_EQ(cap.datagrams[1].t_recv_s, 0.0);
  EXPECT_EQ(cap.skipped_lines, 3);
  ASSERT_EQ(cap.errors.messages.size(), 3U);
  EXPECT_EQ(cap.errors.messages[0].rfind(path + ":2: ", 0), 0U) << cap.errors.messages[0];
  EXPECT_EQ(cap.errors.messages[1], path + R"(:3: field "t_recv": "1.5" is not a number)");
  EXPECT_EQ(cap.errors.messages[2], path + R"(:5: field "src_port": 70000 is not in [0, 65535])");
  EXPECT_THROW(read_capture_file(path + ".absent"), std::runtime_error);
}

TEST(Capture, HexFieldLinesThrowNamingFileAndLine) {
  const std::string path =
      scratch_file("capture_test_pub.jsonl", "{\"s\": \"00ff\"}\n{\"s\": 5}\n");
  try {
    read_hex_field_lines(path, "s");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + R"(:2: field "s": 5 is not a string of hex digit pairs)");
  }
}

TEST(Capture, FieldReadersNameTheFieldAndValue) {
  const auto j = nlohmann::json::parse(R"({"n": -3, "big": 18446744073709551615, "x": 2.5,
                                           "s": "ab", "z": null})");
  EXPECT_EQ(int_field(j, "n", -5, 5), -3);
  EXPECT_THROW(int_field(j, "n", 0, 5), std::runtime_error);
  EXPECT_THROW(int_field(j, "big", 0, 1000), std::runtime_error);
  EXPECT_THROW(int_field(j, "x", 0, 5), std::runtime_error);
  EXPECT_EQ(number_field(j, "n"), -3.0);
  EXPECT_EQ(number_field(j, "x"), 2.5);
  EXPECT_EQ(string_field(j, "s"), "ab");
  EXPECT_EQ(hex_field(j, "s"), (std::vector<std::uint8_t>{0xab}));
  EXPECT_TRUE(has_field(j, "s"));
  EXPECT_FALSE(has_field(j, "z"));
  EXPECT_FALSE(has_field(j, "absent"));
  try {
    string_field(j, "absent");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), R"(field "absent": missing (a string))");
  }
}

}  // namespace
}  // namespace twinsight::net
