#include <gtest/gtest.h>

#include "twinsight/detect/cascade.hpp"
#include "twinsight/detect/detector.hpp"
#include "twinsight/detect/trainer.hpp"

namespace twinsight::detect {
namespace {

TEST(WindowClamp, RaisesBelowTheModelsSmallestScaleAndSaysSo) {
  const WindowHeightClamp c = clamp_min_window_h(30.0, 64);  // smallest: 0.8 x 64 = 51.2
  EXPECT_DOUBLE_EQ(c.given_px, 30.0);
  EXPECT_DOUBLE_EQ(c.used_px, 51.2);
  EXPECT_TRUE(c.raised());
  EXPECT_EQ(clamp_warning("--min-h", c, 64),
            "--min-h 30 is below the smallest window height the model scans (0.8 x its 64 px "
            "window): using 51.2 px");
  const WindowHeightClamp ok = clamp_min_window_h(104.0, 64);
  EXPECT_FALSE(ok.raised());
  EXPECT_DOUBLE_EQ(ok.used_px, 104.0);
  EXPECT_EQ(clamp_warning("--min-h", ok, 64), "");
}

TEST(WindowClamp, DetectorAndTrainerReportTheirClamp) {
  CascadeModel m;
  m.window_w_px = 32;
  m.window_h_px = 64;
  DetectorConfig dc;
  dc.min_window_h_px = 40.0;
  const Detector d(m, dc);
  EXPECT_TRUE(d.min_window_h_clamp().raised());
  EXPECT_DOUBLE_EQ(d.min_window_h_clamp().used_px, 51.2);
  TrainerConfig tc;
  tc.window_h_px = 128;
  tc.min_negative_window_h_px = 80;
  EXPECT_DOUBLE_EQ(mining_min_window_h(tc).used_px, 102.4);
  EXPECT_NE(clamp_warning("--min-neg-h", mining_min_window_h(tc), tc.window_h_px)
                .find("--min-neg-h 80 is below"),
            std::string::npos);
}

}  // namespace
}  // namespace twinsight::detect
