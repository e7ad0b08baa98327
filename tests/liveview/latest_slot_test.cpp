#include "twinsight/liveview/latest_slot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace twinsight::liveview {
namespace {

struct Item {
  std::vector<int> data;
  int seq = -1;
};

TEST(LatestSlot, NewestWinsAndReplacementsAreReported) {
  LatestSlot<Item> slot;
  Item out;
  EXPECT_FALSE(slot.take(out));
  EXPECT_EQ(slot.publish([](Item& it) { it.seq = 1; }), PublishResult::kStored);
  EXPECT_EQ(slot.publish([](Item& it) { it.seq = 2; }), PublishResult::kReplaced);
  ASSERT_TRUE(slot.take(out));
  EXPECT_EQ(out.seq, 2);
  EXPECT_FALSE(slot.take(out));
  EXPECT_EQ(out.seq, 2);  // a failed take leaves `out` alone
}

TEST(LatestSlot, BuffersRotateInsteadOfBeingReallocated) {
  LatestSlot<Item> slot;
  std::vector<const int*> seen;
  Item out;
  for (int i = 0; i < 12; ++i) {
    slot.publish([i](Item& it) {
      it.data.assign(1000, i);
      it.seq = i;
    });
    ASSERT_TRUE(slot.take(out));
    EXPECT_EQ(out.seq, i);
    EXPECT_EQ(out.data[999], i);
    seen.push_back(out.data.data());
  }
  // assign() into a buffer of the same size keeps its allocation: at most 3 distinct.
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  EXPECT_LE(seen.size(), 3U);
}

TEST(LatestSlot, TwoThreadsSeeIncreasingCompleteItems) {
  LatestSlot<Item> slot;
  constexpr int kItems = 20000;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (int i = 0; i < kItems; ++i) {
      slot.publish([i](Item& it) {
        it.data.assign(64, i);
        it.seq = i;
      });
    }
    done.store(true);
  });
  Item out;
  int last = -1, taken = 0;
  bool torn = false, backwards = false;
  for (;;) {
    const bool finished = done.load();
    if (!slot.take(out)) {
      if (finished) break;
      continue;
    }
    ++taken;
    for (int v : out.data) torn |= v != out.seq;
    backwards |= out.seq <= last;
    last = out.seq;
  }
  producer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_GT(taken, 0);
  EXPECT_EQ(last, kItems - 1);
}

}  // namespace
}  // namespace twinsight::liveview
