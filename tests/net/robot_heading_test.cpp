#include "twinsight/net/robot_heading.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "net/fixtures.hpp"

namespace twinsight::net {
namespace {

TEST(RobotHeading, DecodesPublishedFixtureValues) {
  const auto pub = testing::fixture_published("robot_heading_plain");
  ASSERT_EQ(pub.size(), 150U);
  for (std::size_t i = 0; i < pub.size(); ++i) {
    RobotHeadingMsg m;
    ASSERT_EQ(deserialize(pub[i], m), RobotHeadingResult::kOk);
    const double h = 0.01 * static_cast<double>(i);
    EXPECT_EQ(m.stamp_sec, 1700000000U + i / 30);
    EXPECT_EQ(m.stamp_nsec, (i % 30) * 33333333U);
    EXPECT_EQ(m.heading, static_cast<float>(h));
    EXPECT_EQ(m.orientation_pr[0], 0.0);
    EXPECT_EQ(m.orientation_pr[1], 0.0);
    EXPECT_NEAR(m.orientation_pr[2], std::sin(h / 2), 1e-15);
    EXPECT_NEAR(m.orientation_pr[3], std::cos(h / 2), 1e-15);
    EXPECT_EQ(m.fyaw_pr, static_cast<float>(-h));
    EXPECT_EQ(serialize(m), pub[i]);  // byte-identical re-serialisation
  }
}

TEST(RobotHeading, MessageHelperMatchesTheBz2Fixture) {
  const auto dgs = testing::fixture_datagrams("robot_heading_bz2");
  const auto pub = testing::fixture_published("robot_heading_bz2");
  for (std::size_t i = 0; i < pub.size(); ++i) {
    RobotHeadingMsg m;
    ASSERT_EQ(deserialize(pub[i], m), RobotHeadingResult::kOk);
    const auto enc = encode_message(make_robot_heading_message(
        m, static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(i + 1)));
    ASSERT_EQ(enc.size(), 1U);
    EXPECT_EQ(enc[0], dgs[i]) << i;
  }
}

TEST(RobotHeading, RejectsWrongSizeAndStamp) {
  RobotHeadingMsg m;
  m.stamp_nsec = 5;
  auto b = serialize(m);
  ASSERT_EQ(b.size(), kRobotHeadingBytes);
  RobotHeadingMsg out;
  EXPECT_EQ(deserialize(std::span(b.data(), 47), out), RobotHeadingResult::kWrongSize);
  b.push_back(0);
  EXPECT_EQ(deserialize(b, out), RobotHeadingResult::kWrongSize);
  m.stamp_nsec = 1'000'000'000U;
  EXPECT_EQ(deserialize(serialize(m), out), RobotHeadingResult::kBadStamp);
  m.stamp_sec = 12;
  m.stamp_nsec = 999'999'999U;
  ASSERT_EQ(deserialize(serialize(m), out), RobotHeadingResult::kOk);
  EXPECT_EQ(stamp_ns(out), 12'999'999'999LL);
}

}  // namespace
}  // namespace twinsight::net
