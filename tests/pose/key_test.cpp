#include "twinsight/pose/key.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "pose/test_util.hpp"

namespace twinsight::pose {
namespace {

std::string load_error(const std::string& path) {
  try {
    (void)load_team_key(path);
  } catch (const KeyError& e) {
    return e.what();
  }
  return "";
}

class KeyFile : public ::testing::Test {
 protected:
  std::string write(const std::string& contents, mode_t mode, const char* name = "team.key") {
    const std::string path = dir_.file(name);
    EXPECT_TRUE(test::write_file(path, contents, mode)) << path;
    return path;
  }
  test::TempDir dir_;
};

TEST_F(KeyFile, Mode0600HexIsAccepted) {
  const std::string path = write(std::string(test::kTestKeyHex) + "\n", 0600);
  const TeamKey k = load_team_key(path);
  EXPECT_EQ(k.bytes(), test::test_key().bytes());
}

TEST_F(KeyFile, Mode0400IsAccepted) {
  const std::string path = write(test::kTestKeyHex, 0400);
  EXPECT_EQ(load_team_key(path).size(), 32U);
}

TEST_F(KeyFile, Mode0644IsRefusedNamingFileAndMode) {
  const std::string path = write(test::kTestKeyHex, 0644);
  const std::string e = load_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("0644"), std::string::npos) << e;
  EXPECT_NE(e.find("chmod 600"), std::string::npos) << e;
}

TEST_F(KeyFile, AnyGroupOrOtherBitIsRefused) {
  for (mode_t mode : {0640, 0604, 0620, 0602, 0610, 0601, 0660, 0666, 0777}) {
    const std::string path = write(test::kTestKeyHex, mode);
    EXPECT_NE(load_error(path), "") << std::oct << mode;
  }
}

TEST_F(KeyFile, RawBytesAreAccepted) {
  std::string raw(20, '\0');
  for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<char>(0xF0 + i % 16);
  raw[3] = '\n';
  const TeamKey k = load_team_key(write(raw, 0600));
  ASSERT_EQ(k.size(), 20U);
  EXPECT_EQ(k.bytes()[0], 0xF0);
  EXPECT_EQ(k.bytes()[3], '\n');
}

TEST_F(KeyFile, TooShortKeysAreRefused) {
  const std::string hex30 = std::string(test::kTestKeyHex).substr(0, 30);  // 15 bytes
  EXPECT_NE(load_error(write(hex30, 0600)).find("15 bytes"), std::string::npos);
  EXPECT_NE(load_error(write("short raw key!!", 0600)).find("15 bytes"), std::string::npos);
  EXPECT_NE(load_error(write("", 0600)), "");
}

TEST_F(KeyFile, OddHexIsRefused) {
  const std::string hex33 = std::string(test::kTestKeyHex).substr(0, 33);
  EXPECT_NE(load_error(write(hex33, 0600)).find("odd number"), std::string::npos);
}

TEST_F(KeyFile, MissingFileAndDirectoryAreRefused) {
  EXPECT_NE(load_error(dir_.file("nope.key")).find("cannot open"), std::string::npos);
  EXPECT_NE(load_error(dir_.path()).find("not a regular file"), std::string::npos);
  EXPECT_NE(load_error(""), "");
}

TEST_F(KeyFile, HugeFileIsRefused) {
  const std::string path = write(std::string(5000, 'a'), 0600);
  EXPECT_NE(load_error(path).find("too large"), std::string::npos);
}

TEST(TeamKey, MoveLeavesSourceEmpty) {
  TeamKey a = test::test_key();
  TeamKey b = std::move(a);
  EXPECT_EQ(b.size(), 32U);
  EXPECT_EQ(a.size(), 0U);  // NOLINT(bugprone-use-after-move): documented to be wiped
  TeamKey c;
  c = b;
  EXPECT_EQ(c.bytes(), b.bytes());
}

}  // namespace
}  // namespace twinsight::pose
