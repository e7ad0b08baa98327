// A black-box test fixture with a fresh temporary folder per test, files written into it, and a
// team key file of mode 0600 (what twinsightd and `twinsight listen` require).
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace twinsight::blackbox {

class DirFixture : public ::testing::Test {
 protected:
  /// `prefix` names the folder: /tmp/<prefix><pid>_<test name>.
  explicit DirFixture(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string key_file() {
    namespace fs = std::filesystem;
    const std::string key = write("team.key", "00112233445566778899aabbccddeeff0011223344556677\n");
    fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
    return key;
  }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace twinsight::blackbox
