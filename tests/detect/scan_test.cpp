// The shared window grid (scan_level): without screening every fine window
// once; with screening a subset of them, each once, holding every window the
// whole cascade accepts next to a coarse window that passes the screen.
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "twinsight/detect/scan.hpp"
#include "twinsight/detect/synth.hpp"

namespace twinsight::detect {
namespace {

// A 2-stage model on one block: stage 1 passes bright-edged windows, stage 2 all.
CascadeModel tiny_model() {
  CascadeModel m;
  m.blocks = {Block{0, 0, 16, 16}, Block{8, 24, 16, 32}};
  Stage s1;
  WeakLearner w;
  w.kind = WeakKind::kStump;
  w.block = 0;
  w.component = 2;
  w.threshold = 0.3F;
  w.left = -1.0F;
  w.right = 1.0F;
  s1.weak.push_back(w);
  s1.threshold = 0.0F;
  Stage s2 = s1;
  s2.weak[0].block = 1;
  s2.weak[0].component = 4;
  m.stages = {s1, s2};
  return m;
}

using Points = std::multiset<std::pair<int, int>>;

// The tiny model scanned over the green channel of synthetic scene `seed` at scale 1.
struct Level {
  CascadeModel m = tiny_model();
  cv::Mat grey;
  IntegralHog hog;
  ScaledModel sm;
  int sx = 0;
  int sy = 0;

  explicit Level(std::uint64_t seed) {
    cv::extractChannel(make_synth_scene(seed, SynthOptions{}).bgr, grey, 1);
    hog.compute(grey);
    sm = scale_model(m, 1.0, hog.row_stride());
    window_span(m, 1.0, grey.cols, grey.rows, sx, sy);
  }
  // Scans with grid g; the windows visited go to `seen`; returns the coarse windows.
  long long scan(const ScanGrid& g, Points& seen) const {
    std::vector<std::uint8_t> pass;
    return scan_level(m, sm, hog, sx, sy, g, pass, [&](int x, int y) { seen.insert({x, y}); });
  }
};

TEST(ScanLevelTest, UnscreenedGridVisitsEveryWindowOnce) {
  const Level level(3);
  const int sx = level.sx;
  const int sy = level.sy;
  const cv::Mat& grey = level.grey;
  ASSERT_GT(sx, 0);
  ASSERT_GT(sy, 0);
  EXPECT_EQ(sx, grey.cols - 24);
  EXPECT_EQ(sy, grey.rows - 56);
  ScanGrid g;
  g.step = 3;
  g.offset_x = 1;
  g.offset_y = 2;
  Points seen;
  EXPECT_EQ(level.scan(g, seen), 0);
  Points want;
  for (int y = 2; y <= sy; y += 3) {
    for (int x = 1; x <= sx; x += 3) want.insert({x, y});
  }
  EXPECT_EQ(seen, want);
}

TEST(ScanLevelTest, ScreenedGridIsASubsetAroundPassingCoarseWindows) {
  const Level level(4);
  const int sx = level.sx;
  const int sy = level.sy;
  ScanGrid g;
  g.step = 2;
  g.coarse_step = 8;
  g.refine_stages = 1;
  g.offset_x = 3;
  g.offset_y = 5;
  Points seen;
  const long long coarse = level.scan(g, seen);
  const int ncx = (sx - 3) / 8 + 1;
  const int ncy = (sy - 5) / 8 + 1;
  EXPECT_EQ(coarse, static_cast<long long>(ncx) * ncy);
  ASSERT_FALSE(seen.empty());
  std::set<std::pair<int, int>> unique(seen.begin(), seen.end());
  EXPECT_EQ(unique.size(), seen.size()) << "a window visited twice";
  int passing_coarse = 0;
  for (int j = 0; j < ncy; ++j) {
    for (int i = 0; i < ncx; ++i) {
      const int x = 3 + i * 8;
      const int y = 5 + j * 8;
      float margin = 0.0F;
      if (eval_cascade(level.m, level.sm, level.hog.at(x, y), 1, margin) < 1) continue;
      ++passing_coarse;
      // The fine windows within one coarse step of a passing coarse window are scanned.
      for (int dy = -6; dy <= 6; dy += 2) {
        for (int dx = -6; dx <= 6; dx += 2) {
          if (x + dx < 3 || y + dy < 5 || x + dx > sx || y + dy > sy) continue;
          EXPECT_EQ(seen.count({x + dx, y + dy}), 1U) << x + dx << "," << y + dy;
        }
      }
    }
  }
  EXPECT_GT(passing_coarse, 0);
  for (const auto& [x, y] : seen) {
    EXPECT_EQ((x - 3) % 2, 0);
    EXPECT_EQ((y - 5) % 2, 0);
    EXPECT_GE(x, 3);
    EXPECT_LE(x, sx);
    EXPECT_LE(y, sy);
  }
  EXPECT_LT(seen.size(), static_cast<std::size_t>((sx - 3) / 2 + 1) * ((sy - 5) / 2 + 1));
}

}  // namespace
}  // namespace twinsight::detect
