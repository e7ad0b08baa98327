#include "twinsight/daemon/pipeline.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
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

TEST(Pipeline, EachFrameTakesTheObserverStateAtItsCaptureStamp) {
  Pipeline p(config("heading: {enabled: false}\nobserver: {mode: state}\n"
                    "camera: {height_m: 1.5, yaw_rad: 0.0, observer_heading_rad: 0.25}\n"));
  net::ObserverStore store(p.config().observer.store);
  add_default_stages(p, p.config(), nullptr, &store);
  std::vector<pipeline::ObserverFrame> seen;
  p.set_output([&](const FrameResult& r) { seen.push_back(r.observer); });
  constexpr TimeNs kMs = 1'000'000;
  net::ObserverValues v;
  v.pan_rad = 0.0;
  (void)store.add(net::ObserverInput::kHeadJoints, 1000 * kMs, 1000 * kMs, v);
  v.pan_rad = 0.4;
  (void)store.add(net::ObserverInput::kHeadJoints, 1100 * kMs, 1100 * kMs, v);
  Frame f;
  for (TimeNs t : {1050 * kMs, 5000 * kMs}) {  // between the samples; then long after them
    f.stamp_ns = t;
    p.process(f);
  }
  ASSERT_EQ(seen.size(), 2U);
  const geometry::KinematicChainConfig chain;
  EXPECT_NEAR(seen[0].camera.yaw_rad, 0.2, 1e-9);  // interpolated pan, through the chain
  EXPECT_NEAR(seen[0].camera.height_m,
              geometry::camera_pose_from_chain(chain, geometry::nominal_input(chain, 0.2, 0.0))
                  .camera.height_m,
              1e-12);
  EXPECT_EQ(pose::input_state(seen[0].observer.inputs, pose::ObserverInputBit::kHeadJoints),
            pose::InputState::kFresh);
  EXPECT_EQ(seen[0].observer.inputs & pose::kInputsStaticCamera, 0);
  EXPECT_EQ(pose::input_state(seen[0].observer.inputs, pose::ObserverInputBit::kHeading),
            pose::InputState::kMissing);
  EXPECT_EQ(seen[0].heading_rad, 0.25);  // configured heading, flagged missing
  // Long after the samples: the static camera, flagged.
  EXPECT_EQ(seen[1].camera.height_m, 1.5);
  EXPECT_NE(seen[1].observer.inputs & pose::kInputsStaticCamera, 0);
  EXPECT_EQ(pose::input_state(seen[1].observer.inputs, pose::ObserverInputBit::kHeadJoints),
            pose::InputState::kStale);
  const net::ObserverStoreCounters c = store.counters();
  EXPECT_EQ(c.samples, 2U);
  EXPECT_EQ(c.of(net::ObserverInput::kHeadJoints).frames_fresh, 1U);
  EXPECT_EQ(c.of(net::ObserverInput::kHeadJoints).frames_stale, 1U);
  EXPECT_EQ(c.of(net::ObserverInput::kHeading).frames_missing, 2U);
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

/// A streaming source's sample over `period_s`, all counts zero.
StatusSample streaming(const char* source, double period_s) {
  StatusSample s;
  s.source = source;
  s.capture_state = "streaming";
  s.period_s = period_s;
  return s;
}

TEST(Status, FormatsOneLine) {
  StatusSample s = streaming("gst:x", 2.0);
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
            "packets in/out/bad/unknown=0/58/0/0 cfg=3 "
            "latency_ms[p50=14.20 p99=20.50 max=22.25 n=58] "
            "latency_total_ms[p50=14.10 p99=21.00 max=40.00 n=1000] "
            "faults[reopens=1 unknown_sender=7 send_errors=2]");
  EXPECT_EQ(format_systemd_status(s), "streaming: 30.0 fps in, 29.0 fps out, 5 drops, 13.0 ms/frame");
}

TEST(Status, NamesEachHeadingStreamAndTheStaleOnes) {
  using net::HeadingStream;
  using net::StreamState;
  StatusSample s = streaming("sim:crossing", 5.0);
  s.packets_in = 460;
  s.packets_bad = 2;
  s.packets_unknown = 7;
  s.heading_streams = {HeadingStream{1, StreamState::kFresh, 30.04, 12.4, 900},
                       HeadingStream{2, StreamState::kStale, 0.0, 2400.0, 55},
                       HeadingStream{3, StreamState::kNeverHeard, 0.0, 0.0, 0}};
  const std::string line = format_status(s);
  EXPECT_NE(line.find("packets in/out/bad/unknown=460/0/2/7 "), std::string::npos) << line;
  EXPECT_TRUE(line.ends_with(" headings[1=30.0Hz,12ms 2=0.0Hz,2400ms 3=never] stale=[2 3(never)]"))
      << line;
  EXPECT_EQ(format_systemd_status(s),
            "streaming: 0.0 fps in, 0.0 fps out, 0 drops, 0.0 ms/frame, 2 heading streams stale");
  EXPECT_EQ(format_heading_streams({HeadingStream{4, StreamState::kFresh, 10.0, 5.0, 3}}),
            " headings[4=10.0Hz,5ms] stale=none");
  EXPECT_EQ(format_heading_streams({}), "");  // no robots configured: no field
  const auto json = nlohmann::ordered_json::parse(format_status_json(s));
  EXPECT_EQ(json["packets"].dump(), R"({"in":460,"out":0,"bad":2,"unknown":7})");
  EXPECT_EQ(json["heading_streams"][0].dump(),
            R"({"robot_id":1,"state":"fresh","rate_hz":30.04,"age_ms":12.4,"headings":900})");
  EXPECT_EQ(json["heading_streams"][1].dump(),
            R"({"robot_id":2,"state":"stale","rate_hz":0.0,"age_ms":2400.0,"headings":55})");
  EXPECT_EQ(json["heading_streams"][2]["robot_id"], 3);
  EXPECT_EQ(json["heading_streams"][2]["state"], "never");
}

TEST(Status, JsonListsWhatTheCameraLastMadeOfEachRobot) {
  StatusSample s;
  s.robots = {RobotSeen{1, ident::IdState::kIdentified, 33.0, 1.25, -0.5},
              RobotSeen{3, ident::IdState::kLost, std::nullopt, 0.0, 0.0}};
  const auto json = nlohmann::ordered_json::parse(format_status_json(s));
  EXPECT_EQ(json["robots"].dump(),
            R"([{"robot_id":1,"state":"identified","seen_age_ms":33.0,"x_m":1.25,"y_m":-0.5},)"
            R"({"robot_id":3,"state":"lost","seen_age_ms":null,"x_m":0.0,"y_m":0.0}])");
  EXPECT_EQ(nlohmann::json::parse(format_status_json(StatusSample{}))["robots"].dump(), "[]");
}

// Figures keep the precision of their text form (fps 2 decimals, ages 1, positions 3).
TEST(Status, JsonFiguresKeepTheirPrecision) {
  StatusSample s;
  s.period_s = 3.0;
  s.frames_in = 100;
  s.robots = {RobotSeen{1, ident::IdState::kIdentified, 33.06, 1.23456, -0.0004}};
  const auto json = nlohmann::json::parse(format_status_json(s));
  EXPECT_EQ(json["period_s"].dump(), "3.0");
  EXPECT_EQ(json["fps_in"].dump(), "33.33");
  EXPECT_EQ(json["robots"][0]["seen_age_ms"].dump(), "33.1");
  EXPECT_EQ(json["robots"][0]["x_m"].dump(), "1.235");
  EXPECT_EQ(json["robots"][0]["y_m"].dump(), "-0.0");
}

TEST(Status, ObserverInputsAndTheirFallbacksAreShown) {
  StatusSample s = streaming("sim:walk", 0.0);
  EXPECT_EQ(format_observer_status(s.observer), "");  // a fixed camera: no field
  EXPECT_NE(format_status_json(s).find(R"("observer":{"mode":"static")"), std::string::npos);
  s.observer.mode = ObserverStatus::Mode::kState;
  s.observer.last = {net::InputStatus::kFresh, net::InputStatus::kStale,
                     net::InputStatus::kMissing, net::InputStatus::kMissing};
  s.observer.frames = 52;
  s.observer.stale_frames = {0, 12, 0, 0};
  s.observer.missing_frames = {0, 0, 52, 52};
  s.observer.samples = {60, 40, 0, 0};
  s.observer.datagrams = 100;
  s.observer.bad = 2;
  const std::string line = format_status(s);
  EXPECT_TRUE(line.ends_with(
      " observer[heading=fresh head_joints=stale trunk=missing field_pose=missing "
      "stale_frames=0/12/0/0 missing_frames=0/0/52/52 frames=52 datagrams=100 bad=2 unknown=0]"))
      << line;
  EXPECT_TRUE(format_systemd_status(s).ends_with(", static camera (head joints not fresh)"))
      << format_systemd_status(s);
  const std::string json = format_status_json(s);
  EXPECT_NE(json.find(R"("observer":{"mode":"state","heading":{"status":"fresh","stale_frames":0,)"
                      R"("missing_frames":0,"samples":60},"head_joints":{"status":"stale",)"
                      R"("stale_frames":12,)"),
            std::string::npos)
      << json;
  EXPECT_TRUE(json.ends_with(R"("frames":52,"datagrams":100,"bad":2,"unknown_sender":0}})")) << json;
  EXPECT_TRUE(nlohmann::json::accept(json)) << json;
}

TEST(Status, TheFinalLineSaysItCoversTheWholeRun) {
  StatusSample s;
  s.kind = StatusKind::kFinal;
  s.source = "gst:x";
  s.capture_state = "stopped";
  s.period_s = 35.04;
  s.frames_in = 700;
  EXPECT_TRUE(
      format_status(s).starts_with("final status (35.0 s): src=gst:x state=stopped "
                                   "fps_in=20.0 "))
      << format_status(s);
  EXPECT_NE(format_status_json(s).find(R"("kind":"final")"), std::string::npos);
}

}  // namespace
}  // namespace twinsight::daemon
