#include <gtest/gtest.h>

#include <string>

#include "twinsight/ident/identifier.hpp"

namespace twinsight::ident {
namespace {

IdentifierConfig parse(const std::string& yaml) {
  return parse_identifier_config(config::Map::load_string(yaml, "ident.yaml"));
}

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(IdentifierConfig, EmptyMappingGivesDefaults) {
  const IdentifierConfig c = parse("{}");
  const IdentifierConfig d;
  EXPECT_EQ(c.mode, CostMode::kImproved);
  EXPECT_EQ(c.tau_frames, d.tau_frames);
  EXPECT_EQ(c.buffer_length_frames, d.buffer_length_frames);
  EXPECT_DOUBLE_EQ(c.image_diagonal_px, d.image_diagonal_px);
  EXPECT_EQ(c.robot_ids, (std::vector<int>{1, 2, 3}));  // the shipped team
}

TEST(IdentifierConfig, ReadsEveryKey) {
  const IdentifierConfig c = parse(
      "{mode: paper, tau_frames: 3, buffer_length_frames: 8, image_diagonal_px: 800,"
      " include_tentative: true, robot_ids: [1, 2, 5], use_heading_confidence: false,"
      " bound_bonus: 0.1, max_mean_heading_error_rad: 0.9, hold_cost: 0.8,"
      " rebind_max_distance_m: 0.5, label_memory_s: 20, max_prediction_s: 0.5,"
      " position_time_constant_s: 0.3, velocity_time_constant_s: 0.7,"
      " filter_reset_distance_m: 2.0}");
  EXPECT_EQ(c.mode, CostMode::kPaper);
  EXPECT_EQ(c.tau_frames, 3);
  EXPECT_EQ(c.buffer_length_frames, 8);
  EXPECT_DOUBLE_EQ(c.image_diagonal_px, 800.0);
  EXPECT_TRUE(c.include_tentative);
  EXPECT_EQ(c.robot_ids, (std::vector<int>{1, 2, 5}));
  EXPECT_FALSE(c.use_heading_confidence);
  EXPECT_DOUBLE_EQ(c.bound_bonus, 0.1);
  EXPECT_DOUBLE_EQ(c.max_mean_heading_error_rad, 0.9);
  EXPECT_DOUBLE_EQ(c.hold_cost, 0.8);
  EXPECT_DOUBLE_EQ(c.rebind_max_distance_m, 0.5);
  EXPECT_DOUBLE_EQ(c.label_memory_s, 20.0);
  EXPECT_DOUBLE_EQ(c.max_prediction_s, 0.5);
  EXPECT_DOUBLE_EQ(c.position_time_constant_s, 0.3);
  EXPECT_DOUBLE_EQ(c.velocity_time_constant_s, 0.7);
  EXPECT_DOUBLE_EQ(c.filter_reset_distance_m, 2.0);
}

TEST(IdentifierConfig, ErrorsNameKeyAndValue) {
  const std::pair<const char*, const char*> cases[] = {
      {"{mode: fancy}", "ident.yaml: mode: got 'fancy', expected one of: paper, improved"},
      {"{tau_frames: 0}", "tau_frames: got '0'"},
      {"{tau_frames: 12, buffer_length_frames: 10}", "tau_frames: got '12', expected at most"},
      {"{robot_ids: [1, 2.5]}", "robot_ids: got 'a sequence', expected a sequence of integers"},
      {"{bound_bonus: -1}", "bound_bonus: got '-1'"},
      {"{tau_frame: 3}", "tau_frame: unknown key"},
  };
  for (const auto& [yaml, fragment] : cases) {
    const std::string err = error_of(yaml);
    EXPECT_NE(err.find(fragment), std::string::npos) << yaml << "\n" << err;
  }
}

}  // namespace
}  // namespace twinsight::ident
