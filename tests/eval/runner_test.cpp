#include "twinsight/eval/runner.hpp"

#include <gtest/gtest.h>

namespace twinsight::eval {
namespace {

TEST(HeadingFeed, AddsBroadcastsInArrivalOrderAndDropsLostOnes) {
  dataset::Sequence seq;
  auto rec = [](int id, TimeNs recv, double h, bool lost) {
    dataset::HeadingRecord r;
    r.robot_id = id;
    r.recv_stamp_ns = recv;
    r.sender_stamp_ns = recv - from_seconds(0.01);
    r.heading_rad = h;
    r.lost = lost;
    return r;
  };
  // Grouped per frame as the sim writes them: a late arrival comes first in the file.
  seq.headings = {rec(1, from_seconds(0.30), 0.3, false), rec(1, from_seconds(0.10), 0.1, false),
                  rec(1, from_seconds(0.20), 0.2, true), rec(1, from_seconds(0.15), 0.15, false)};
  net::HeadingStore store;
  HeadingFeed feed(seq);
  feed.feed_until(from_seconds(0.16), store);
  EXPECT_EQ(store.size(1), 2U);  // 0.10 and 0.15, although 0.30 is listed first
  feed.feed_until(from_seconds(1.0), store);
  EXPECT_EQ(store.size(1), 3U);  // the lost one never arrives
}

TEST(Stats, MedianAndPercentile) {
  EXPECT_DOUBLE_EQ(median({}), 0.0);
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(percentile({5, 1, 4, 2, 3}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({5, 1, 4, 2, 3}, 1.0), 5.0);
}

}  // namespace
}  // namespace twinsight::eval
