// The identifier's state types on their own (include/twinsight/ident/state.hpp).
#include "twinsight/ident/state.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace twinsight::ident {
namespace {

TEST(BindingGuard, NewBindingStandsAfterConfirmFramesInARow) {
  BindingGuard guard(3);
  EXPECT_TRUE(guard.admit(1, 5, 5)) << "its current tracklet: no new binding";
  EXPECT_TRUE(guard.admit(1, -1, 5)) << "no choice: nothing to confirm";
  EXPECT_FALSE(guard.admit(1, 7, 5));
  EXPECT_FALSE(guard.admit(1, 7, 5));
  EXPECT_TRUE(guard.admit(1, 7, 5)) << "third frame in a row";
  EXPECT_FALSE(guard.admit(1, 8, 7)) << "counting starts again";
}

TEST(BindingGuard, ADifferentChoiceOrAGapRestartsTheCount) {
  BindingGuard guard(2);
  EXPECT_FALSE(guard.admit(1, 7, 5));
  EXPECT_FALSE(guard.admit(1, 8, 5)) << "another tracklet: from 1 again";
  EXPECT_TRUE(guard.admit(1, 8, 5));
  EXPECT_FALSE(guard.admit(2, 7, -1)) << "robots count apart";
  EXPECT_TRUE(guard.admit(2, -1, -1));
  EXPECT_FALSE(guard.admit(2, 7, -1)) << "a frame without the choice restarts it";
  BindingGuard at_once(1);
  EXPECT_TRUE(at_once.admit(1, 7, 5));
}

std::vector<track::Tracklet> at(const std::vector<cv::Rect2f>& boxes) {
  std::vector<track::Tracklet> v(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    v[k].id = static_cast<int>(k) + 10;
    v[k].box = boxes[k];
  }
  return v;
}

TEST(EncounterLog, RecordsMeetingsUntilConfirmedOrGone) {
  const std::vector<track::Tracklet> ts =
      at({{0.F, 0.F, 10.F, 20.F}, {5.F, 0.F, 10.F, 20.F}, {50.F, 0.F, 10.F, 20.F}});
  const std::vector<const track::Tracklet*> rows = {&ts[0], &ts[1], &ts[2]};
  EncounterLog log;
  log.record(rows, 0.3, 100);
  EXPECT_EQ(log.since(10), 100);
  EXPECT_EQ(log.since(11), 100);
  EXPECT_FALSE(log.since(12)) << "far from both";
  log.record(rows, 0.6, 200);
  EXPECT_EQ(log.since(10), 100) << "50 % overlap does not meet at 0.6";
  log.confirm(10);
  EXPECT_FALSE(log.since(10));
  log.forget_gone({ts[0], ts[2]});
  EXPECT_FALSE(log.since(11)) << "tracklet 11 is gone";
  EXPECT_TRUE(tracklet_alive(ts, 12));
  EXPECT_FALSE(tracklet_alive(ts, 13));
}

}  // namespace
}  // namespace twinsight::ident
