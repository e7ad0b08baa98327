// The live view's access rules: which bind addresses need a token, the token's form, where a
// request carries it, and the verdict.
#include "twinsight/liveview/access.hpp"

#include <gtest/gtest.h>

#include <set>

namespace twinsight::liveview {
namespace {

TEST(BindScope, OnlyLoopbackAddressesAreLoopback) {
  for (const char* a : {"127.0.0.1", "127.1.2.3", "::1", "::ffff:127.0.0.1"}) {
    EXPECT_EQ(bind_scope(a), BindScope::kLoopback) << a;
  }
  for (const char* a : {"0.0.0.0", "::", "192.168.1.10", "10.0.0.1", "::ffff:10.0.0.1", "fe80::1",
                        "not-an-address"}) {
    EXPECT_EQ(bind_scope(a), BindScope::kBeyondLoopback) << a;
  }
}

TEST(AccessToken, ConfiguredWinsGeneratedBeyondLoopbackNoneOnLoopback) {
  const std::string mine = "team-nimbro-token-0001";
  EXPECT_EQ(resolve_access_token(mine, BindScope::kLoopback).token, mine);
  EXPECT_EQ(resolve_access_token(mine, BindScope::kBeyondLoopback).source,
            TokenSource::kConfigured);
  const AccessToken open = resolve_access_token("", BindScope::kLoopback);
  EXPECT_EQ(open.source, TokenSource::kNone);
  EXPECT_TRUE(open.token.empty());
  const AccessToken drawn = resolve_access_token("", BindScope::kBeyondLoopback);
  EXPECT_EQ(drawn.source, TokenSource::kGenerated);
  EXPECT_TRUE(is_valid_token(drawn.token)) << drawn.token;
}

TEST(AccessToken, GeneratedTokensAre128BitHexAndDiffer) {
  std::set<std::string> seen;
  for (int i = 0; i < 50; ++i) {
    const std::string t = generate_token();
    ASSERT_EQ(t.size(), 32U);
    EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos) << t;
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 50U);
}

TEST(AccessToken, ValidFormIs16To128UrlSafeCharacters) {
  EXPECT_TRUE(is_valid_token("abcdefghijklmnop"));
  EXPECT_TRUE(is_valid_token("A-Z_a.z~0123456789"));
  EXPECT_FALSE(is_valid_token("short"));
  EXPECT_FALSE(is_valid_token(std::string(129, 'a')));
  EXPECT_FALSE(is_valid_token("has space in it!!"));
  EXPECT_FALSE(is_valid_token("amp&ersand=query1"));
}

TEST(PresentedToken, QueryParameterThenBearerHeader) {
  EXPECT_EQ(presented_token("/status.json?token=abc", ""), "abc");
  EXPECT_EQ(presented_token("/stream.mjpg?retry=5&token=xyz&z=1", ""), "xyz");
  EXPECT_EQ(presented_token("/?notatoken=1", "Bearer hdr"), "hdr");
  EXPECT_EQ(presented_token("/", "Bearer hdr"), "hdr");
  EXPECT_FALSE(presented_token("/", "Basic dXNlcjpwdw=="));
  EXPECT_FALSE(presented_token("/frame.jpg", ""));
  EXPECT_EQ(presented_token("/?token=", ""), "");  // present and empty: a wrong token
}

TEST(CheckAccess, OpenWithoutATokenElseExactMatchOnly) {
  EXPECT_EQ(check_access("", std::nullopt), AccessVerdict::kAllowed);
  EXPECT_EQ(check_access("", std::string("anything")), AccessVerdict::kAllowed);
  const std::string t = "0123456789abcdef";
  EXPECT_EQ(check_access(t, std::nullopt), AccessVerdict::kMissingToken);
  EXPECT_EQ(check_access(t, std::string(t)), AccessVerdict::kAllowed);
  EXPECT_EQ(check_access(t, std::string("0123456789abcdeF")), AccessVerdict::kWrongToken);
  EXPECT_EQ(check_access(t, std::string("0123456789abcde")), AccessVerdict::kWrongToken);
  EXPECT_EQ(check_access(t, std::string("0123456789abcdef0")), AccessVerdict::kWrongToken);
  EXPECT_EQ(check_access(t, std::string("")), AccessVerdict::kWrongToken);
}

}  // namespace
}  // namespace twinsight::liveview
