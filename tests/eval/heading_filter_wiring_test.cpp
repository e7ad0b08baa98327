// The pipeline's heading filter (heading.filter): with it off, every
// observation carries the heading stage's own estimate; with it on, each
// observation associated with a tracklet carries that tracklet's filtered
// heading, in out.observations and in the tracklet's history alike, while
// raw_headings() keeps the per-frame estimates. Real sim frames, real models.
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "twinsight/core/angle.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/sim/scenario.hpp"
#include "twinsight/sim/sequence_writer.hpp"
#include "twinsight/sim/world.hpp"

namespace twinsight::eval {
namespace {
namespace fs = std::filesystem;

constexpr int kFrames = 40;

class HeadingFilterWiring : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::string(TWINSIGHT_BINARY_DIR) + "/heading_filter_seq_" + std::to_string(::getpid());
    fs::remove_all(dir_);
    const sim::Scenario s =
        sim::load_scenario(std::string(TWINSIGHT_SOURCE_DIR) + "/config/scenarios/crossing.yaml");
    sim::World world(s, 77);
    sim::SequenceWriter writer(dir_, world, 77);
    for (int i = 0; i < kFrames; ++i) writer.write(world.step());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string dir_;
};
std::string HeadingFilterWiring::dir_;

struct Counts {
  int observations = 0;
  int associated = 0;
  int differs_from_raw = 0;
  int history_mismatch = 0;
  int raw_mismatch = 0;
};

Counts run(const std::string& dir, bool filter) {
  pipeline::ProcessorConfig cfg;
  cfg.heading.filter.enabled = filter;
  cfg.heading.filter.raw_gate_rad = 0.0;  // always the filtered heading (the gate keeps most raw)
  Counts c;
  RunOptions opt;
  opt.on_frame = [&](int, const pipeline::FrameOutput& out, const pipeline::FrameProcessor& proc) {
    const auto& raw = proc.raw_headings();
    if (raw.size() != out.observations.size()) ++c.raw_mismatch;
    for (std::size_t j = 0; j < out.observations.size() && j < raw.size(); ++j) {
      const Observation& o = out.observations[j];
      if (!o.has_heading) continue;
      ++c.observations;
      if (angle_distance(o.rel_heading_rad, raw[j].rel_heading_rad) > 1e-9) ++c.differs_from_raw;
      for (const track::Tracklet& t : out.tracklets) {
        if (t.history.empty() || !t.history.front().detected ||
            t.history.front().stamp_ns != out.stamp_ns || !(t.history.front().obs.box == o.box)) {
          continue;
        }
        ++c.associated;
        if (t.history.front().obs.rel_heading_rad != o.rel_heading_rad ||
            t.history.front().obs.heading_confidence != o.heading_confidence) {
          ++c.history_mismatch;
        }
      }
    }
  };
  run_sequence(dataset::load_sequence(dir), cfg, {}, {}, opt);
  return c;
}

TEST_F(HeadingFilterWiring, OffKeepsTheRawHeadingOnReplacesItForTrackedObservations) {
  const Counts off = run(dir_, false);
  ASSERT_GT(off.observations, 2 * kFrames);  // the crossing scene has robots to see
  EXPECT_EQ(off.raw_mismatch, 0);
  EXPECT_EQ(off.differs_from_raw, 0);
  EXPECT_EQ(off.history_mismatch, 0);

  const Counts on = run(dir_, true);
  EXPECT_EQ(on.raw_mismatch, 0);
  EXPECT_EQ(on.observations, off.observations);
  EXPECT_GT(on.associated, on.observations / 2);
  EXPECT_GT(on.differs_from_raw, on.observations / 4);
  EXPECT_EQ(on.history_mismatch, 0);
}

}  // namespace
}  // namespace twinsight::eval
