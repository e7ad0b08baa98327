#include "twinsight/metrics/mot_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace twinsight::metrics {
namespace {

std::string seq_path(const std::string& seq, const std::string& file) {
  return std::string(TWINSIGHT_TEST_DATA_DIR) + "/motchallenge/" + seq + "/" + file;
}

std::vector<SequenceReport> tud_reports() {
  std::vector<SequenceReport> reps;
  for (const char* s : {"TUD-Campus", "TUD-Stadtmitte"}) {
    reps.push_back(evaluate_sequence(s, read_mot_file(seq_path(s, "gt.txt")),
                                     read_mot_file(seq_path(s, "tracker_result.txt"))));
  }
  return reps;
}

TEST(MotJson, ParsesBackWithSequencesAndCombined) {
  const std::vector<SequenceReport> reps = tud_reports();
  const std::string text = format_mot_json(reps, {});
  EXPECT_EQ(text, format_mot_json(reps, {}));  // deterministic
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_DOUBLE_EQ(j.at("iou_threshold").get<double>(), 0.5);
  ASSERT_EQ(j.at("sequences").size(), 2u);
  const nlohmann::json& campus = j.at("sequences").at(0);
  EXPECT_EQ(campus.at("name"), "TUD-Campus");
  EXPECT_EQ(campus.at("mt_convention"), "devkit");
  EXPECT_NEAR(campus.at("mota").get<double>(), .526462, 1e-3);
  EXPECT_NEAR(campus.at("idf1").get<double>(), .557659, 1e-3);
  EXPECT_NEAR(campus.at("hota").get<double>(), 0.391397, 1e-3);
  EXPECT_EQ(campus.at("counts").at("fn"), 150);
  EXPECT_EQ(campus.at("counts").at("mt"), 1);
  const nlohmann::json& pa = campus.at("per_alpha");
  ASSERT_EQ(pa.at("alpha").size(), static_cast<std::size_t>(kHotaAlphas));
  EXPECT_DOUBLE_EQ(pa.at("alpha").at(0).get<double>(), 0.05);
  EXPECT_EQ(pa.at("tp").at(3).get<int>(), reps[0].hota.tp_alpha[3]);

  const SequenceReport c = combine_reports(reps);
  const nlohmann::json& comb = j.at("combined");
  EXPECT_EQ(comb.at("name"), "COMBINED");
  EXPECT_DOUBLE_EQ(comb.at("hota").get<double>(), c.hota.hota);
  EXPECT_DOUBLE_EQ(comb.at("assa").get<double>(), c.hota.assa);
  EXPECT_NEAR(comb.at("mota").get<double>(), .555116, 1e-3);
  EXPECT_EQ(comb.at("counts").at("fn"), 602);
  EXPECT_EQ(comb.at("counts").at("gt_ids"), 18);
}

TEST(MotJson, NoSequenceGivesEmptyCombined) {
  const nlohmann::json j = nlohmann::json::parse(format_mot_json({}, {}));
  EXPECT_TRUE(j.at("sequences").empty());
  EXPECT_EQ(j.at("combined").at("counts").at("tp"), 0);
}

}  // namespace
}  // namespace twinsight::metrics
