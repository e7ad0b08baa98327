// `twinsight sim --random` and a `random:` scenario file, black-box: the drawn YAML
// beside the sequence renders it again; `twinsight eval` names a team the config
// cannot identify.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "blackbox/dir_fixture.hpp"
#include "blackbox/proc.hpp"

namespace twinsight::blackbox {
namespace {

class SimRandomCliBlackbox : public DirFixture {
 protected:
  SimRandomCliBlackbox() : DirFixture("twinsight_sim_random_cli_") {}
  static std::string read(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

TEST_F(SimRandomCliBlackbox, NeedsASeed) {
  Proc p({TWINSIGHT_CLI_PATH, "sim", "--random", "--out", (dir_ / "x").string()});
  EXPECT_EQ(p.wait_exit(60), 2) << p.output();
  EXPECT_NE(p.output().find("needs --seed N"), std::string::npos) << p.output();
}

TEST_F(SimRandomCliBlackbox, WrittenScenarioRendersTheSameSequence) {
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string();
  Proc p({TWINSIGHT_CLI_PATH, "sim", "--random", "--seed", "200101", "--frames", "3", "--size",
          "320x180", "--out", a});
  ASSERT_EQ(p.wait_exit(120), 0) << p.output();
  ASSERT_NE(read(a + "/scenario.yaml").find("name: random_200101"), std::string::npos);
  Proc q({TWINSIGHT_CLI_PATH, "sim", "--scenario", a + "/scenario.yaml", "--frames", "3", "--size",
          "320x180", "--out", b});
  ASSERT_EQ(q.wait_exit(120), 0) << q.output();
  EXPECT_EQ(read(a + "/gt.csv"), read(b + "/gt.csv"));
  EXPECT_EQ(read(a + "/headings.csv"), read(b + "/headings.csv"));
  EXPECT_EQ(read(a + "/frames/000002.png"), read(b + "/frames/000002.png"));
}

TEST_F(SimRandomCliBlackbox, EvalNamesTheRobotsTheConfigCannotIdentify) {
  const std::string file = (dir_ / "five.yaml").string(), seq = (dir_ / "five").string();
  std::ofstream(file) << "name: five\nrandom: {robots: [5, 5], opponents: [0, 0]}\n";
  Proc p({TWINSIGHT_CLI_PATH, "sim", "--scenario", file, "--seed", "200102", "--frames", "2",
          "--out", seq});
  ASSERT_EQ(p.wait_exit(120), 0) << p.output();
  Proc e({TWINSIGHT_CLI_PATH, "eval", "--seq", seq, "--config",
          std::string(TWINSIGHT_SOURCE_DIR) + "/config/twinsight.yaml"});
  EXPECT_EQ(e.wait_exit(120), 0) << e.output();
  EXPECT_NE(e.output().find("identifier.robot_ids is [1, 2, 3]: robots ["), std::string::npos)
      << e.output();
  EXPECT_NE(e.output().find("cannot be identified"), std::string::npos) << e.output();
}

}  // namespace
}  // namespace twinsight::blackbox
