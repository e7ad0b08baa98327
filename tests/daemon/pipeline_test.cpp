#include "twinsight/daemon/pipeline.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "twinsight/daemon/config_handover.hpp"
#include "twinsight/daemon/status.hpp"

namespace twinsight::daemon {
namespace {

std::shared_ptr<const AppConfig> config(const std::string& yaml) {
  return std::make_shared<AppConfig>(load_app_config_text(yaml, "t.yaml"));
}

/// Records the order it ran in and what config it saw.
class ProbeStage final : public Stage {
 public:
  ProbeStage(const char* name, std::vector<std::string>& log, bool fail)
      : name_(name), log_(log), fail_(fail) {}
  const char* name() const override { return name_; }
  void configure(const AppConfig& cfg) override {
    log_.push_back(std::string(name_) + ":configure:" + cfg.logging.level);
  }
  Status run(const Frame& frame, FrameResult& result) override {
    log_.push_back(std::string(name_) + ":" + std::to_string(frame.seq));
    result.out.observations.emplace_back();
    return fail_ ? Status::error(StatusCode::kInternal, "probe") : Status::ok();
  }

 private:
  const char* name_;
  std::vector<std::string>& log_;
  bool fail_;
};

TEST(Pipeline, DefaultStagesMakeNothingUpFromAnEmptyFrame) {
  Pipeline p(config("heading: {enabled: false}"));
  add_default_stages(p, p.config(), nullptr);
  int outputs = 0;
  p.set_output([&](const FrameResult& r) {
    EXPECT_TRUE(r.out.observations.empty());  // no made-up data
    EXPECT_EQ(r.seq, 7U);
    EXPECT_EQ(r.stamp_ns, 123);
    ++outputs;
  });
  Frame f;
  f.seq = 7;
  f.stamp_ns = 123;
  p.process(f);
  EXPECT_EQ(outputs, 1);
  EXPECT_EQ(p.stats().frames.load(), 1U);
  EXPECT_EQ(p.stats().busy_since_ns.load(), 0);
  ASSERT_EQ(p.stage_count(), 7U);  // config, detect, heading, foot, ground, track, identify
  EXPECT_EQ(p.stats().stages[1].failures.load(), 1U);  // detect refused the empty frame
}

TEST(Pipeline, RunsStagesInOrderCountsAndReconfigures) {
  std::vector<std::string> log;
  Pipeline p(config("logging: {level: info}"));
  p.add_stage(std::make_unique<ProbeStage>("a", log, false));
  p.add_stage(std::make_unique<ProbeStage>("b", log, true));
  std::size_t seen_obs = 0;
  p.set_output([&](const FrameResult& r) { seen_obs = r.out.observations.size(); });
  Frame f;
  f.seq = 1;
  p.process(f);
  EXPECT_EQ(seen_obs, 2U);
  p.apply_config(config("logging: {level: debug}"), 2);
  f.seq = 2;
  p.process(f);
  const std::vector<std::string> want = {"a:configure:info",  "b:configure:info",  "a:1", "b:1",
                                         "a:configure:debug", "b:configure:debug", "a:2", "b:2"};
  EXPECT_EQ(log, want);
  EXPECT_EQ(seen_obs, 2U);  // the result is cleared between frames
  ASSERT_EQ(p.stats().stages.size(), 2U);
  EXPECT_EQ(p.stats().stages[0].name, "a");
  EXPECT_EQ(p.stats().stages[0].runs.load(), 2U);
  EXPECT_EQ(p.stats().stages[0].failures.load(), 0U);
  EXPECT_EQ(p.stats().stages[1].failures.load(), 2U);
  EXPECT_EQ(p.config_generation(), 2U);
  EXPECT_THROW(p.add_stage(std::make_unique<ProbeStage>("c", log, false)), std::logic_error);
}

TEST(ConfigHandover, PipelineTakesNewSnapshotsOnlyWhenPublished) {
  ConfigHandover h(config("logging: {level: info}"));
  std::uint64_t seen = 1;
  EXPECT_EQ(h.take_if_newer(seen), nullptr);
  std::atomic<bool> done{false};
  std::thread reader([&] {
    std::uint64_t s = 1;
    std::string last = "info";
    while (!done.load()) {
      if (auto c = h.take_if_newer(s)) last = c->logging.level;
    }
    if (auto c = h.take_if_newer(s)) last = c->logging.level;
    EXPECT_EQ(last, "error");
    EXPECT_EQ(s, 11U);
  });
  for (int i = 0; i < 10; ++i) h.publish(config(i == 9 ? "logging: {level: error}" : "{}"));
  done.store(true);
  reader.join();
  EXPECT_EQ(h.generation(), 11U);
  auto c = h.take_if_newer(seen);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(seen, 11U);
}

TEST(Status, FormatsOneLine) {
  StatusSample s;
  s.source = "gst:x";
  s.capture_state = "streaming";
  s.period_s = 2.0;
  s.frames_in = 60;
  s.frames_out = 58;
  s.drops = 2;
  s.drops_total = 5;
  s.src_gaps_total = 4;
  s.stage_ms = {{"detect", 12.5}};
  s.total_ms = 13.0;
  s.packets_out = 58;
  s.config_generation = 3;
  s.latency = {58, 14.2, 20.5, 22.25};
  s.latency_total = {1000, 14.1, 21.0, 40.0};
  s.source_reopens_total = 1;
  s.unknown_senders_total = 7;
  s.send_errors_total = 2;
  EXPECT_EQ(format_status(s),
            "status: src=gst:x state=streaming fps_in=30.0 fps_out=29.0 drops=2 (total 5) "
            "src_gaps=4 src_failures=0 ms[total=13.00 detect=12.50] "
            "packets in/out/bad=0/58/0 cfg=3 "
            "latency_ms[p50=14.20 p99=20.50 max=22.25 n=58] "
            "latency_total_ms[p50=14.10 p99=21.00 max=40.00 n=1000] "
            "faults[reopens=1 unknown_sender=7 send_errors=2]");
  EXPECT_EQ(format_systemd_status(s), "streaming: 30.0 fps in, 29.0 fps out, 5 drops, 13.0 ms/frame");
}

}  // namespace
}  // namespace twinsight::daemon
