#include "twinsight/core/paths.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace twinsight {
namespace {
namespace fs = std::filesystem;

// A throwaway tree: <root>/usr/bin/twinsightd, <root>/usr/share/twinsight, <root>/src/data.
class DataLayoutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("twinsight_paths_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "usr" / "bin");
    std::ofstream(root_ / "usr" / "bin" / "twinsightd") << "";
    fs::create_directories(root_ / "src" / "data" / "models");
    fs::create_directories(root_ / "build");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(DataLayoutTest, InstalledBinaryFindsShareBesideItsBinFolder) {
  fs::create_directories(root_ / "usr" / "share" / "twinsight");
  DataLookup in;
  in.exe_path = (root_ / "usr" / "bin" / "twinsightd").string();
  in.source_dir = (root_ / "src").string();  // present, but an installed binary ignores it
  in.install_dir = "/nonexistent/share/twinsight";
  const DataLayout l = find_data_layout(in);
  EXPECT_TRUE(l.installed);
  EXPECT_EQ(l.data_dir, (root_ / "usr" / "share" / "twinsight").string());
  EXPECT_EQ(l.scenario_dir, (root_ / "usr" / "share" / "twinsight" / "scenarios").string());
}

TEST_F(DataLayoutTest, BuildTreeBinaryUsesTheSourceTree) {
  DataLookup in;
  in.exe_path = (root_ / "build" / "twinsightd").string();  // no build/../share/twinsight
  in.source_dir = (root_ / "src").string();
  in.install_dir = (root_ / "usr" / "share" / "twinsight").string();
  const DataLayout l = find_data_layout(in);
  EXPECT_FALSE(l.installed);
  EXPECT_EQ(l.data_dir, (root_ / "src" / "data").string());
  EXPECT_EQ(l.scenario_dir, (root_ / "src" / "config" / "scenarios").string());
}

TEST_F(DataLayoutTest, EnvironmentWinsOverEverything) {
  fs::create_directories(root_ / "usr" / "share" / "twinsight");
  DataLookup in;
  in.env_data_dir = (root_ / "elsewhere").string();
  in.exe_path = (root_ / "usr" / "bin" / "twinsightd").string();
  in.source_dir = (root_ / "src").string();
  const DataLayout l = find_data_layout(in);
  EXPECT_TRUE(l.installed);
  EXPECT_EQ(l.data_dir, (root_ / "elsewhere").string());
  EXPECT_EQ(l.scenario_dir, (root_ / "elsewhere" / "scenarios").string());
}

TEST_F(DataLayoutTest, CopiedBinaryWithoutSourceTreeFallsBackToTheInstallPrefix) {
  DataLookup in;
  in.exe_path = (root_ / "build" / "twinsightd").string();
  in.source_dir = (root_ / "gone").string();
  in.install_dir = "/usr/share/twinsight";
  const DataLayout l = find_data_layout(in);
  EXPECT_TRUE(l.installed);
  EXPECT_EQ(l.data_dir, "/usr/share/twinsight");
}

TEST(DataPath, ResolvesUnderTheLayoutsDataDir) {
  // This test binary lives in the build tree: the source tree's data/.
  const DataLayout& l = data_layout();
  EXPECT_TRUE(fs::is_directory(l.data_dir)) << l.data_dir;
  EXPECT_EQ(resolve_data_path("data/models/heading"), l.data_dir + "/models/heading");
  EXPECT_EQ(resolve_data_path("models/detector.yml"), l.data_dir + "/models/detector.yml");
  EXPECT_EQ(resolve_data_path("/abs/file.yaml"), "/abs/file.yaml");
  EXPECT_EQ(resolve_data_path(""), "");
}

}  // namespace
}  // namespace twinsight
