#include "twinsight/io/capture_thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace twinsight::io {
namespace {

/// A source that fails on purpose: it delivers `frames_per_session` frames,
/// then vanishes (kUnavailable); the next `failed_opens` open() calls fail,
/// then it comes back. Thread-safe counters for the test to read.
class FlakySource final : public FrameSource {
 public:
  FlakySource(int frames_per_session, int failed_opens, int sessions)
      : per_session_(frames_per_session), failed_opens_(failed_opens), sessions_(sessions) {}
  Status open() override {
    opens_.fetch_add(1);
    if (vanished_ && pending_failures_ > 0) {
      --pending_failures_;
      return Status::error(StatusCode::kNotFound, "flaky: still gone");
    }
    vanished_ = false;
    in_session_ = 0;
    return Status::ok();
  }
  Status read(Frame& out) override {
    if (in_session_ == per_session_) {
      ++session_;
      vanished_ = true;
      pending_failures_ = failed_opens_;
      if (session_ >= sessions_) return Status::error(StatusCode::kEndOfStream, "flaky: done");
      return Status::error(StatusCode::kUnavailable, "flaky: vanished");
    }
    ++in_session_;
    out.bgr = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(1));
    out.stamp_ns = 0;  // the capture thread stamps it
    out.seq = seq_++;
    return Status::ok();
  }
  void close() override {}
  [[nodiscard]] std::string describe() const override { return "flaky"; }
  std::atomic<int> opens_{0};

 private:
  int per_session_, failed_opens_, sessions_;
  int in_session_ = 0, session_ = 0, pending_failures_ = 0;
  bool vanished_ = false;
  std::uint64_t seq_ = 0;
};

TEST(CaptureThread, ReopensAVanishedSourceWithBackoff) {
  SpscQueue<Frame> q(64);
  auto src = std::make_unique<FlakySource>(5, 2, 3);
  FlakySource* raw = src.get();
  CaptureThread cap(std::move(src), q, {EndAction::kStop, 1, 4});
  ASSERT_TRUE(cap.open_now().is_ok());
  cap.start();
  Frame f;
  std::uint64_t n = 0;
  while (q.wait_pop(f) == PopResult::kItem) {
    EXPECT_GT(f.stamp_ns, 0);
    ++n;
  }
  // 3 sessions of 5 frames; between sessions 2 failed opens then a good one.
  EXPECT_EQ(n, 15U);
  EXPECT_EQ(cap.frames(), 15U);
  EXPECT_EQ(cap.reopens(), 2U);
  EXPECT_EQ(cap.open_failures(), 4U);
  EXPECT_EQ(cap.read_failures(), 2U);
  EXPECT_EQ(cap.ends(), 1U);
  EXPECT_EQ(raw->opens_.load(), 1 + 2 * 3);
  EXPECT_EQ(cap.state(), CaptureState::kEnded);
  EXPECT_NE(cap.last_error().find("flaky"), std::string::npos);
  cap.stop();
}

TEST(CaptureThread, EndWithReopenLoopsUntilStopped) {
  SpscQueue<Frame> q(4);
  CaptureThread cap(std::make_unique<FlakySource>(3, 0, 1000000), q,
                    {EndAction::kReopen, 1, 1});
  cap.start();
  Frame f;
  std::uint64_t n = 0;
  while (n < 20 && q.wait_pop(f) == PopResult::kItem) ++n;
  EXPECT_EQ(n, 20U);
  cap.stop();
  EXPECT_EQ(cap.state(), CaptureState::kEnded);
  EXPECT_GE(cap.reopens(), 5U);
  while (q.wait_pop(f) == PopResult::kItem) ++n;  // closed by stop(): terminates
  EXPECT_EQ(q.produced(), q.consumed() + q.dropped());
}

TEST(CaptureThread, StartsReopeningWhenTheFirstOpenFails) {
  // A missing folder never opens: the thread keeps retrying in kReopening.
  SpscQueue<Frame> q(2);
  SourceConfig c;
  c.kind = SourceKind::kFolder;
  c.target = "/nonexistent/twinsight_frames";
  MadeSource m = make_source(c);
  ASSERT_NE(m.source, nullptr);
  CaptureThread cap(std::move(m.source), q, {EndAction::kReopen, 1, 2});
  EXPECT_FALSE(cap.open_now().is_ok());
  cap.start();
  while (cap.open_failures() < 4) std::this_thread::yield();
  EXPECT_EQ(cap.state(), CaptureState::kReopening);
  cap.stop();
  EXPECT_EQ(cap.state(), CaptureState::kEnded);
  EXPECT_EQ(cap.frames(), 0U);
  EXPECT_TRUE(q.closed());
}

TEST(CaptureThread, StateNames) {
  EXPECT_STREQ(to_string(CaptureState::kStreaming), "streaming");
  EXPECT_STREQ(to_string(CaptureState::kReopening), "reopening");
  EXPECT_STREQ(to_string(CaptureState::kEnded), "ended");
}

}  // namespace
}  // namespace twinsight::io
