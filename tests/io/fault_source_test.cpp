// The injected camera fault: a source that vanishes mid-stream and comes back.
#include "twinsight/io/fault_source.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "twinsight/io/capture_thread.hpp"
#include "twinsight/io/source_config.hpp"

namespace twinsight::io {
namespace {

/// An endless well-behaved source; counts opens and closes.
class EndlessSource final : public FrameSource {
 public:
  Status open() override {
    ++opens;
    open_ = true;
    return Status::ok();
  }
  Status read(Frame& out) override {
    if (!open_) return Status::error(StatusCode::kUnavailable, "endless: closed");
    out.bgr = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(7));
    out.stamp_ns = 0;
    out.seq = seq_++;
    return Status::ok();
  }
  void close() override {
    ++closes;
    open_ = false;
  }
  [[nodiscard]] std::string describe() const override { return "endless"; }
  int opens = 0, closes = 0;

 private:
  bool open_ = false;
  std::uint64_t seq_ = 0;
};

TEST(FaultySource, VanishesAfterNFramesRefusesOpensThenReturns) {
  auto inner = std::make_unique<EndlessSource>();
  EndlessSource* raw = inner.get();
  TimeNs now = 1'000'000'000;
  FaultySource s(std::move(inner), {3, 500, false}, [&] { return now; });
  EXPECT_EQ(s.describe(), "endless");
  ASSERT_TRUE(s.open().is_ok());
  Frame f;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(s.read(f).is_ok()) << i;
  const Status gone = s.read(f);
  EXPECT_EQ(gone.code, StatusCode::kUnavailable);
  EXPECT_NE(gone.message.find("vanished after 3 frames"), std::string::npos) << gone.message;
  EXPECT_EQ(raw->closes, 1);  // unplugged: the device went away
  s.close();                  // the capture thread closes it: nothing more to close
  EXPECT_EQ(raw->closes, 1);
  now += 499'000'000;
  const Status refused = s.open();
  EXPECT_EQ(refused.code, StatusCode::kUnavailable);
  EXPECT_NE(refused.message.find("not present"), std::string::npos);
  EXPECT_EQ(raw->opens, 1);
  now += 1'000'000;
  ASSERT_TRUE(s.open().is_ok());
  EXPECT_EQ(raw->opens, 2);
  // No repeat: it stays.
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(s.read(f).is_ok()) << i;
  EXPECT_EQ(s.counters().vanishes, 1U);
  EXPECT_EQ(s.counters().refused_opens, 1U);
  EXPECT_EQ(s.counters().returns, 1U);
}

TEST(FaultySource, RepeatVanishesEveryNFrames) {
  TimeNs now = 0;
  FaultySource s(std::make_unique<EndlessSource>(), {2, 0, true}, [&] { return now; });
  ASSERT_TRUE(s.open().is_ok());
  Frame f;
  int good = 0, vanished = 0;
  for (int i = 0; i < 30; ++i) {
    if (s.read(f).is_ok()) {
      ++good;
    } else {
      ++vanished;
      ASSERT_TRUE(s.open().is_ok());  // vanish_for_ms 0: back at once
    }
  }
  EXPECT_EQ(good, 20);
  EXPECT_EQ(vanished, 10);
  EXPECT_EQ(s.counters().returns, 10U);
}

TEST(FaultySource, CaptureThreadRecoversAndFramesFlowAgain) {
  // Real clock and thread: 5 frames, gone for 30 ms, reopened with 4 ms .. 8 ms backoff.
  SpscQueue<Frame> q(256);
  auto inner = std::make_unique<EndlessSource>();
  CaptureThread cap(
      std::make_unique<FaultySource>(std::move(inner), SourceFaultConfig{5, 30, false}), q,
      {EndAction::kReopen, 4, 8});
  ASSERT_TRUE(cap.open_now().is_ok());
  cap.start();
  Frame f;
  std::uint64_t n = 0;
  while (n < 50 && q.wait_pop(f) == PopResult::kItem) ++n;
  cap.stop();
  EXPECT_EQ(n, 50U);
  EXPECT_EQ(cap.read_failures(), 1U);  // the vanish
  EXPECT_GE(cap.open_failures(), 1U);  // refused while away (30 ms > first backoff 4 ms)
  EXPECT_EQ(cap.reopens(), 1U);
  EXPECT_NE(cap.last_error().find("injected fault"), std::string::npos) << cap.last_error();
}

TEST(FaultySource, ConfigKeysAndMakeSourceWrapping) {
  const SourceConfig off = parse_source_config(config::Map::load_string("uri: folder:/x\n", "t"));
  EXPECT_EQ(off.fault.vanish_after_frames, 0);
  MadeSource plain = make_source(off);
  EXPECT_EQ(dynamic_cast<FaultySource*>(plain.source.get()), nullptr);
  const SourceConfig on = parse_source_config(config::Map::load_string(
      "uri: folder:/x\nfault: {vanish_after_frames: 90, vanish_for_ms: 1500, repeat: true}\n",
      "t"));
  EXPECT_EQ(on.fault.vanish_after_frames, 90);
  EXPECT_EQ(on.fault.vanish_for_ms, 1500);
  EXPECT_TRUE(on.fault.repeat);
  MadeSource wrapped = make_source(on);
  ASSERT_NE(dynamic_cast<FaultySource*>(wrapped.source.get()), nullptr);
  EXPECT_EQ(wrapped.source->describe(), "folder:/x");
  try {
    (void)parse_source_config(
        config::Map::load_string("uri: folder:/x\nfault: {vanish_for_ms: -3}\n", "f.yaml"));
    FAIL() << "accepted a negative vanish_for_ms";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fault.vanish_for_ms"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_source_config(
                   config::Map::load_string("uri: folder:/x\nfault: {after: 3}\n", "f.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace twinsight::io
