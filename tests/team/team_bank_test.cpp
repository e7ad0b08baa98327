#include "twinsight/team/team_bank.hpp"

#include <gtest/gtest.h>

namespace twinsight::team {
namespace {

TEST(TeamBank, VerdictPerTrackletAndDeadOnesDropped) {
  TeamConfig c;
  c.enabled = true;
  c.min_views = 3;
  TeamBank bank(c);
  for (int i = 0; i < 5; ++i) {
    bank.observe(1, MarkerStatus::kMarked);
    bank.observe(2, MarkerStatus::kPlain);
    bank.observe(3, MarkerStatus::kUnjudged);
  }
  EXPECT_EQ(bank.verdict(1), TeamVerdict::kOpponent);
  EXPECT_EQ(bank.verdict(2), TeamVerdict::kOwn);
  EXPECT_EQ(bank.verdict(3), TeamVerdict::kUnknown) << "no judged view";
  EXPECT_EQ(bank.verdict(9), TeamVerdict::kUnknown) << "never observed";
  bank.retain({2});
  EXPECT_EQ(bank.size(), 1U);
  EXPECT_EQ(bank.verdict(1), TeamVerdict::kUnknown);
  EXPECT_EQ(bank.verdict(2), TeamVerdict::kOwn);
}

}  // namespace
}  // namespace twinsight::team
