#include "twinsight/io/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "twinsight/core/frame.hpp"

namespace twinsight::io {
namespace {

TEST(SpscQueue, RejectsZeroCapacity) {
  EXPECT_THROW(SpscQueue<int>(0), std::invalid_argument);
}

TEST(SpscQueue, FifoWhileNotFull) {
  SpscQueue<int> q(4);
  EXPECT_FALSE(q.push(1));
  EXPECT_FALSE(q.push(2));
  int v = 0;
  ASSERT_EQ(q.try_pop(v), PopResult::kItem);
  EXPECT_EQ(v, 1);
  ASSERT_EQ(q.try_pop(v), PopResult::kItem);
  EXPECT_EQ(v, 2);
  EXPECT_EQ(q.try_pop(v), PopResult::kEmpty);
  EXPECT_EQ(q.dropped(), 0U);
}

TEST(SpscQueue, NewestWinsWhenFull) {
  SpscQueue<int> q(3);
  for (int i = 1; i <= 5; ++i) q.push(i);
  EXPECT_EQ(q.size(), 3U);
  EXPECT_EQ(q.dropped(), 2U);
  int v = 0;
  for (int want = 3; want <= 5; ++want) {
    ASSERT_EQ(q.try_pop(v), PopResult::kItem);
    EXPECT_EQ(v, want);
  }
  EXPECT_EQ(q.produced(), q.consumed() + q.dropped());
}

TEST(SpscQueue, PopLatestSkipsAndCounts) {
  SpscQueue<int> q(8);
  for (int i = 0; i < 6; ++i) q.push(i);
  int v = -1;
  ASSERT_EQ(q.try_pop_latest(v), PopResult::kItem);
  EXPECT_EQ(v, 5);
  EXPECT_EQ(q.dropped(), 5U);
  EXPECT_EQ(q.consumed(), 1U);
  EXPECT_EQ(q.try_pop_latest(v), PopResult::kEmpty);
}

TEST(SpscQueue, CloseDrainsThenReportsClosed) {
  SpscQueue<int> q(2);
  q.push(7);
  q.close();
  int v = 0;
  EXPECT_EQ(q.wait_pop(v), PopResult::kItem);
  EXPECT_EQ(v, 7);
  EXPECT_EQ(q.wait_pop(v), PopResult::kClosed);
}

TEST(SpscQueue, OwnsMoveOnlyItems) {
  SpscQueue<std::unique_ptr<int>> q(2);
  for (int i = 0; i < 5; ++i) q.push(std::make_unique<int>(i));  // drops free memory (ASan)
  std::unique_ptr<int> p;
  ASSERT_EQ(q.try_pop(p), PopResult::kItem);
  EXPECT_EQ(*p, 3);
  // One item is left in the queue for the destructor.
}

// Fast producer, slow consumer, real threads. Exact accounting and order.
void stress(std::size_t capacity, bool latest, std::uint64_t n) {
  SpscQueue<std::uint64_t> q(capacity);
  std::atomic<bool> go{false};
  std::thread producer([&] {
    while (!go.load()) std::this_thread::yield();
    for (std::uint64_t i = 0; i < n; ++i) q.push(i);
    q.close();
  });
  std::vector<std::uint64_t> got;
  got.reserve(n);
  std::mt19937 rng(42);
  std::uint64_t sink = 0;
  go.store(true);
  std::uint64_t v = 0;
  while (q.wait_pop(v, latest) == PopResult::kItem) {
    got.push_back(v);
    // Slow consumer: some work per item, now and then a yield.
    const unsigned work = rng() % 2000;
    for (unsigned k = 0; k < work; ++k) sink += k ^ v;
    if (rng() % 64 == 0) std::this_thread::yield();
  }
  producer.join();
  EXPECT_NE(sink, 1U);  // keep the work
  EXPECT_EQ(q.produced(), n);
  EXPECT_EQ(q.consumed(), got.size());
  EXPECT_EQ(q.produced(), q.consumed() + q.dropped());
  EXPECT_GT(q.dropped(), 0U) << "consumer was not slower than the producer";
  for (std::size_t i = 1; i < got.size(); ++i) ASSERT_LT(got[i - 1], got[i]) << "at " << i;
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back(), n - 1) << "the newest item must never be lost";
}

TEST(SpscQueueStress, FastProducerSlowConsumerCapacity1) { stress(1, false, 200000); }
TEST(SpscQueueStress, FastProducerSlowConsumerCapacity4) { stress(4, false, 200000); }
TEST(SpscQueueStress, PopLatestCapacity3) { stress(3, true, 200000); }

TEST(SpscQueueStress, FramesWithImages) {
  SpscQueue<Frame> q(2);
  constexpr std::uint64_t kN = 5000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN; ++i) {
      Frame f;
      f.bgr = cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(static_cast<double>(i % 256)));
      f.seq = i;
      q.push(std::move(f));
    }
    q.close();
  });
  Frame f;
  std::uint64_t last = 0;
  bool first = true;
  while (q.wait_pop(f) == PopResult::kItem) {
    ASSERT_EQ(f.bgr.at<cv::Vec3b>(3, 3)[0], f.seq % 256);
    if (!first) {
      ASSERT_LT(last, f.seq);
    }
    last = f.seq;
    first = false;
  }
  producer.join();
  EXPECT_EQ(last, kN - 1);
  EXPECT_EQ(q.produced(), q.consumed() + q.dropped());
}

}  // namespace
}  // namespace twinsight::io
