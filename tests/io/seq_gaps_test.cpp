#include "twinsight/io/seq_gaps.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace twinsight::io {
namespace {

struct Step {
  std::uint64_t seq;
  SeqStep step;
  std::uint64_t gaps;
};

struct Case {
  const char* name;
  std::vector<Step> steps;
};

TEST(SeqGapCounter, TableOfSequences) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  const std::vector<Case> cases = {
      {"first frame", {{0, SeqStep::kFirst, 0}}},
      {"first frame not at 0", {{41, SeqStep::kFirst, 0}}},
      {"consecutive",
       {{0, SeqStep::kFirst, 0},
        {1, SeqStep::kForward, 0},
        {2, SeqStep::kForward, 0},
        {3, SeqStep::kForward, 0}}},
      {"jump of 3", {{5, SeqStep::kFirst, 0}, {8, SeqStep::kForward, 2}}},
      {"backwards resets the baseline",
       {{0, SeqStep::kFirst, 0},
        {1, SeqStep::kForward, 0},
        {10, SeqStep::kForward, 8},
        {0, SeqStep::kRestart, 0},
        {1, SeqStep::kForward, 0},  // counted from the new baseline, not from 10
        {3, SeqStep::kForward, 1}}},
      {"repeat is a restart",
       {{7, SeqStep::kFirst, 0}, {7, SeqStep::kRestart, 0}, {8, SeqStep::kForward, 0}}},
      {"wrap is a restart",
       {{kMax - 1, SeqStep::kFirst, 0}, {kMax, SeqStep::kForward, 0}, {0, SeqStep::kRestart, 0}}},
      {"largest jump", {{0, SeqStep::kFirst, 0}, {kMax, SeqStep::kForward, kMax - 1}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    SeqGapCounter counter;
    for (std::size_t i = 0; i < c.steps.size(); ++i) {
      SCOPED_TRACE(i);
      const SeqObservation o = counter.observe(c.steps[i].seq);
      EXPECT_EQ(o.step, c.steps[i].step);
      EXPECT_EQ(o.gaps, c.steps[i].gaps);
    }
  }
}

TEST(SeqGapCounter, ResetMakesTheNextFrameAFirstFrame) {
  SeqGapCounter counter;
  EXPECT_EQ(counter.observe(3).step, SeqStep::kFirst);
  counter.reset();
  const SeqObservation o = counter.observe(9);  // would be a gap of 5 without the reset
  EXPECT_EQ(o.step, SeqStep::kFirst);
  EXPECT_EQ(o.gaps, 0U);
  EXPECT_EQ(counter.observe(11).gaps, 1U);
}

}  // namespace
}  // namespace twinsight::io
