#include <gtest/gtest.h>

#include "twinsight/detect/baseline.hpp"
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
  EXPECT_EQ(clamp_warning("--min-h", c),
            "--min-h 30 is below the smallest window height the model scans (0.8 x its 64 px "
            "window): using 51.2 px");
  const WindowHeightClamp ok = clamp_min_window_h(104.0, 64);
  EXPECT_FALSE(ok.raised());
  EXPECT_DOUBLE_EQ(ok.used_px, 104.0);
  EXPECT_EQ(clamp_warning("--min-h", ok), "");
}

TEST(WindowClamp, DetectorAndTrainerReportTheirClamp) {
  CascadeModel m;
  m.window_w_px = 32;
  m.window_h_px = 64;
  DetectorConfig dc;
  dc.min_window_h_px = 40.0;
  dc.upscale_octave = UpscaleOctave::kOff;
  const Detector d(m, dc);
  EXPECT_TRUE(d.min_window_h_clamp().raised());
  EXPECT_DOUBLE_EQ(d.min_window_h_clamp().used_px, 51.2);
  dc.upscale_octave = UpscaleOctave::kOn;  // the 2x octave reaches 0.4 x 64 = 25.6 px
  EXPECT_FALSE(Detector(m, dc).min_window_h_clamp().raised());
  dc.min_window_h_px = 20.0;
  EXPECT_EQ(clamp_warning("detector.min_window_h_px", Detector(m, dc).min_window_h_clamp()),
            "detector.min_window_h_px 20 is below the smallest window height the model scans "
            "(0.4 x its 64 px window): using 25.6 px");
  BaselineModel bm;
  bm.window_h_px = 64;
  dc.min_window_h_px = 40.0;
  const BaselineDetector base(bm, dc);  // detectMultiScale never shrinks its window
  EXPECT_DOUBLE_EQ(base.min_window_h_clamp().used_px, 64.0);
  EXPECT_NE(clamp_warning("--min-h", base.min_window_h_clamp()).find("(1 x its 64 px window)"),
            std::string::npos);
  TrainerConfig tc;
  tc.window_h_px = 128;
  tc.min_negative_window_h_px = 80;
  EXPECT_DOUBLE_EQ(mining_min_window_h(tc).used_px, 102.4);
  EXPECT_NE(clamp_warning("--min-neg-h", mining_min_window_h(tc))
                .find("--min-neg-h 80 is below"),
            std::string::npos);
}

TEST(WindowClamp, OctaveOfSendsSmallWindowsToTheUpscaledOctaveOnlyWhenOn) {
  int octave = 0;
  double s = 0.0;
  octave_of(0.5, UpscaleOctave::kOn, octave, s);
  EXPECT_EQ(octave, -1);
  EXPECT_DOUBLE_EQ(s, 1.0);
  octave_of(0.5, UpscaleOctave::kOff, octave, s);
  EXPECT_EQ(octave, 0);
  EXPECT_DOUBLE_EQ(s, 0.5);
  for (const double rel : {0.8, 1.0, 1.7, 3.3}) {  // from kMinWindowScale up: as octave_of(rel)
    int o1 = 0, o2 = 0;
    double s1 = 0.0, s2 = 0.0;
    octave_of(rel, o1, s1);
    octave_of(rel, UpscaleOctave::kOn, o2, s2);
    EXPECT_EQ(o1, o2) << rel;
    EXPECT_DOUBLE_EQ(s1, s2) << rel;
  }
  EXPECT_DOUBLE_EQ(min_window_scale(UpscaleOctave::kOn), 0.4);
  EXPECT_DOUBLE_EQ(min_window_scale(UpscaleOctave::kOff), 0.8);
}

}  // namespace
}  // namespace twinsight::detect
