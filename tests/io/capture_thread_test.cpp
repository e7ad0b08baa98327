#include "twinsight/io/capture_thread.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "twinsight/sim/live.hpp"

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
  EXPECT_EQ(cap.seq_gaps(), 0U);  // seq runs on across the sessions without holes
  EXPECT_EQ(cap.seq_restarts(), 0U);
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

/// The real paced LiveSim behind a reader that is late once: before frame `late_before` the
/// read waits 300 ms (ten frame periods at 30 fps), so LiveSim skips the frames whose instant
/// passed, leaving a gap in Frame::seq (as tests/sim/broadcast_test.cpp shows on LiveSim
/// alone). Ends the stream after `frames` frames so that the capture thread stops by itself
/// with every frame read counted. Test-only: SimSource keeps its LiveSim private, and the
/// capture thread reads as fast as rendering allows, so only a late reader makes LiveSim skip.
class LateReaderSim final : public FrameSource {
 public:
  LateReaderSim(int frames, int late_before) : frames_(frames), late_before_(late_before) {}
  Status open() override {
    sim::LiveSimConfig c;
    c.scenario = "crossing";
    c.seed = 7;
    c.heading_address = "";  // no broadcasts needed
    c.paced = true;
    c.loop = false;
    c.width_px = 160;
    c.height_px = 90;
    live_ = std::make_unique<sim::LiveSim>(c);
    return Status::ok();
  }
  Status read(Frame& out) override {
    if (read_ == frames_) return Status::error(StatusCode::kEndOfStream, "late: done");
    if (read_++ == late_before_) std::this_thread::sleep_for(std::chrono::milliseconds(300));
    return live_->read(out);
  }
  void close() override {}
  [[nodiscard]] std::string describe() const override { return "late-sim"; }
  /// Read after the capture thread has ended.
  [[nodiscard]] std::uint64_t frames_skipped() const { return live_->frames_skipped(); }
  [[nodiscard]] TimeNs period_ns() const { return from_seconds(1.0 / live_->scenario().fps); }

 private:
  int frames_, late_before_;
  int read_ = 0;
  std::unique_ptr<sim::LiveSim> live_;
};

TEST(CaptureThread, CountsTheFramesALiveSimSkippedForALateReader) {
  SpscQueue<Frame> q(64);  // holds every frame: the test sees each seq
  auto src = std::make_unique<LateReaderSim>(8, 3);
  LateReaderSim* raw = src.get();
  CaptureThread cap(std::move(src), q, {EndAction::kStop, 1, 1});
  ASSERT_TRUE(cap.open_now().is_ok());
  cap.start();
  Frame f;
  std::uint64_t n = 0, first = 0, last = 0;
  while (q.wait_pop(f) == PopResult::kItem) {
    if (n++ == 0) first = f.seq;
    last = f.seq;
  }
  cap.stop();
  ASSERT_EQ(n, 8U);
  EXPECT_EQ(q.dropped(), 0U);
  // The capture's total is exactly what LiveSim skipped, and what the seqs seen say...
  EXPECT_EQ(cap.seq_gaps(), raw->frames_skipped());
  EXPECT_EQ(cap.seq_gaps(), last - first - (n - 1));
  EXPECT_EQ(cap.seq_restarts(), 0U);
  // ...and the 300 ms wait made LiveSim skip at least (300 ms - one period) / period frames.
  const TimeNs period_ns = raw->period_ns();
  const auto min_skipped = static_cast<std::uint64_t>((from_seconds(0.3) - period_ns) / period_ns);
  EXPECT_GE(cap.seq_gaps(), min_skipped);
  EXPECT_GT(min_skipped, 0U);
}

TEST(CaptureThread, AReopenedSourceNumberingAfreshIsNeitherAGapNorARestart) {
  // A folder of 3 images replayed with on_end: reopen numbers its frames 0, 1, 2, 0, 1, 2, ...
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("twinsight_capture_loop_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(),
                            cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(10.0 * i))));
  }
  SourceConfig c;
  c.kind = SourceKind::kFolder;
  c.target = dir.string();
  MadeSource m = make_source(c);
  ASSERT_NE(m.source, nullptr);
  SpscQueue<Frame> q(64);
  CaptureThread cap(std::move(m.source), q, {EndAction::kReopen, 1, 1});
  ASSERT_TRUE(cap.open_now().is_ok());
  cap.start();
  while (cap.reopens() < 3) std::this_thread::yield();
  cap.stop();
  EXPECT_GE(cap.frames(), 9U);
  EXPECT_EQ(cap.seq_gaps(), 0U);
  EXPECT_EQ(cap.seq_restarts(), 0U);  // the baseline is reset at each reopen
  fs::remove_all(dir);
}

TEST(CaptureThread, StateNames) {
  EXPECT_STREQ(to_string(CaptureState::kStreaming), "streaming");
  EXPECT_STREQ(to_string(CaptureState::kReopening), "reopening");
  EXPECT_STREQ(to_string(CaptureState::kEnded), "ended");
}

}  // namespace
}  // namespace twinsight::io
