#include "twinsight/dataset/sequence.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace twinsight::dataset {
namespace {

std::string make_sequence(const std::string& name, const std::string& meta) {
  const std::string dir = std::string(TWINSIGHT_BINARY_DIR) + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/frames.csv")
      << "frame,stamp_ns,observer_x_m,observer_y_m,observer_heading_rad,cam_height_m,"
         "cam_pitch_rad,cam_roll_rad\n0,1000,0,0,0,1,0.3,0\n";
  if (!meta.empty()) std::ofstream(dir + "/meta.yaml") << meta;
  return dir;
}

TEST(Sequence, ReadsTheOpponentsOfMetaYaml) {
  const Sequence s =
      load_sequence(make_sequence("seq_opp", "robot_ids: [1, 2, 11]\nopponent_ids: [11]\n"));
  EXPECT_EQ(s.opponent_ids, (std::vector<int>{11}));
  EXPECT_TRUE(s.is_opponent(11));
  EXPECT_FALSE(s.is_opponent(1));
  EXPECT_TRUE(load_sequence(make_sequence("seq_nometa", "")).opponent_ids.empty());
}

TEST(Sequence, MalformedOpponentsNameTheFile) {
  const std::string dir = make_sequence("seq_badopp", "opponent_ids: [eleven]\n");
  try {
    (void)load_sequence(dir);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("meta.yaml: opponent_ids"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twinsight::dataset
