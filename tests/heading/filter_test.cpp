#include "twinsight/heading/filter.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "twinsight/core/angle.hpp"

namespace twinsight::heading {
namespace {

constexpr TimeNs kFrameNs = 33'333'333;  // 30 fps

/// Class probabilities of an SVM that "sees" rho: 0.8 split linearly between
/// the two class centres around rho, 0.2 spread over all classes.
std::array<double, kNumClasses> seen(double rho) {
  std::array<double, kNumClasses> p{};
  p.fill(0.2 / kNumClasses);
  double x = std::fmod(rho, 2.0 * kPi);
  if (x < 0.0) x += 2.0 * kPi;
  x /= deg_to_rad(36.0);
  const int k = static_cast<int>(std::floor(x)) % kNumClasses;
  const double t = x - std::floor(x);
  p[static_cast<std::size_t>(k)] += 0.8 * (1.0 - t);
  p[static_cast<std::size_t>((k + 1) % kNumClasses)] += 0.8 * t;
  return p;
}

HeadingPrediction raw_of(double rho) {
  HeadingPrediction p;
  p.probability = seen(rho);
  p.rel_heading_rad = rho;
  p.confidence = 0.8;
  return p;
}

HeadingFilterConfig enabled_config() {
  HeadingFilterConfig c;
  c.enabled = true;
  return c;
}

TEST(HeadingFilter, OutliersAndFrontBackFlipsAreSuppressed) {
  // Constant absolute heading 50 deg seen from an observer whose offset sweeps
  // (robot walks across the image); 30 % of the frames are wrong: half a
  // front/back flip, half a random class.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  HeadingBayesFilter f(enabled_config());
  const double truth = deg_to_rad(50.0);
  double raw_err = 0.0;
  double filt_err = 0.0;
  int counted = 0;
  for (int i = 0; i < 300; ++i) {
    const double offset = deg_to_rad(-40.0 + 0.25 * i);
    const double rho = wrap_angle(truth - offset);
    double seen_rho = rho;
    const double r = u(rng);
    if (r < 0.15) seen_rho = wrap_angle(rho + kPi);
    else if (r < 0.3) seen_rho = wrap_angle(deg_to_rad(360.0 * u(rng)));
    const FilteredHeading out = f.update(i * kFrameNs, seen(seen_rho), offset, 1.0);
    EXPECT_NEAR(wrap_angle(out.abs_heading_rad - offset), out.rel_heading_rad, 1e-9);
    if (i < 10) continue;
    raw_err += angle_distance(class_centre_rad(heading_class(seen_rho)), rho);
    filt_err += angle_distance(out.rel_heading_rad, rho);
    ++counted;
  }
  raw_err /= counted;
  filt_err /= counted;
  EXPECT_LT(rad_to_deg(filt_err), 8.0);
  EXPECT_GT(raw_err, 3.0 * filt_err);
  EXPECT_GT(f.estimate().confidence, 0.5);
}

TEST(HeadingFilter, FollowsATurningRobot) {
  HeadingBayesFilter f(enabled_config());
  const double rate = 0.9;  // rad/s: the sim's turn rate (src/sim/motion.cpp kTurnRate)
  double worst = 0.0;
  for (int i = 0; i < 240; ++i) {
    const double truth = wrap_angle(rate * i * to_seconds(kFrameNs));
    const FilteredHeading out = f.update(i * kFrameNs, seen(truth), 0.0, 1.0);
    if (i >= 15) worst = std::max(worst, angle_distance(out.abs_heading_rad, truth));
  }
  EXPECT_LT(rad_to_deg(worst), 18.0);
}

TEST(HeadingFilter, UninformativeFramesAndGaps) {
  HeadingFilterConfig cfg = enabled_config();
  cfg.max_dt_s = 0.5;
  HeadingBayesFilter f(cfg);
  std::array<double, kNumClasses> flat{};
  flat.fill(1.0 / kNumClasses);
  FilteredHeading out = f.update(0, flat, 0.3, 1.0);
  EXPECT_LT(out.confidence, 0.15);  // 36 of 360 deg of a uniform posterior: 0.1
  for (int i = 1; i < 30; ++i) out = f.update(i * kFrameNs, seen(deg_to_rad(-100.0)), 0.0, 1.0);
  EXPECT_LT(rad_to_deg(angle_distance(out.abs_heading_rad, deg_to_rad(-100.0))), 10.0);
  // Weight 0: prediction only, the estimate stays.
  out = f.update(30 * kFrameNs, seen(deg_to_rad(80.0)), 0.0, 0.0);
  EXPECT_LT(rad_to_deg(angle_distance(out.abs_heading_rad, deg_to_rad(-100.0))), 10.0);
  // A gap over max_dt_s restarts: one frame of a new heading wins at once.
  out = f.update(30 * kFrameNs + from_seconds(2.0), seen(deg_to_rad(80.0)), 0.0, 1.0);
  EXPECT_LT(rad_to_deg(angle_distance(out.abs_heading_rad, deg_to_rad(80.0))), 18.0);
  // A stamp going backwards is dt = 0, not a crash or a restart.
  out = f.update(kFrameNs, seen(deg_to_rad(80.0)), 0.0, 1.0);
  EXPECT_LT(rad_to_deg(angle_distance(out.abs_heading_rad, deg_to_rad(80.0))), 18.0);
  double sum = 0.0;
  for (double p : f.posterior()) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(HeadingFilter, SplitProbabilitiesGiveAHeadingBetweenClassCentres) {
  // Every frame says "class 0 or class 1, equally": the fused heading is the
  // 18 deg between them, not snapped to either centre.
  HeadingBayesFilter f(enabled_config());
  std::array<double, kNumClasses> p{};
  p[0] = 0.45;
  p[1] = 0.45;
  p[5] = 0.1;
  FilteredHeading out;
  for (int i = 0; i < 100; ++i) out = f.update(i * kFrameNs, p, 0.0, 1.0);
  EXPECT_NEAR(rad_to_deg(out.abs_heading_rad), 18.0, 3.0);
  // 60 / 40: closer to class 0 but still between.
  HeadingBayesFilter g(enabled_config());
  p[0] = 0.54;
  p[1] = 0.36;
  for (int i = 0; i < 100; ++i) out = g.update(i * kFrameNs, p, 0.0, 1.0);
  EXPECT_GT(rad_to_deg(out.abs_heading_rad), 2.0);
  EXPECT_LT(rad_to_deg(out.abs_heading_rad), 16.0);
}

TEST(HeadingFilter, BankFiltersPerTrackletAndDropsDeadOnes) {
  HeadingFilterBank bank(enabled_config());
  FilteredHeading one, two;
  for (int i = 0; i < 5; ++i) {
    one = bank.update(1, i * kFrameNs, raw_of(deg_to_rad(0.0)), 0.0, 1.0);
    two = bank.update(2, i * kFrameNs, raw_of(deg_to_rad(180.0)), 0.0, 1.0);
  }
  EXPECT_EQ(bank.size(), 2U);
  EXPECT_EQ(one.stamp_ns, 4 * kFrameNs);
  EXPECT_LT(angle_distance(one.abs_heading_rad, 0.0), deg_to_rad(10.0));
  EXPECT_LT(angle_distance(two.abs_heading_rad, kPi), deg_to_rad(10.0));
  bank.retain({2});
  EXPECT_EQ(bank.size(), 1U);
  // Tracklet 1's filter is gone: a new one starts from the uniform prior, so a single
  // 90 deg estimate is followed at once, where the old filter (sure of 0 deg) would not.
  const FilteredHeading fresh = bank.update(1, 5 * kFrameNs, raw_of(deg_to_rad(90.0)), 0.0, 1.0);
  EXPECT_LT(angle_distance(fresh.abs_heading_rad, deg_to_rad(90.0)), deg_to_rad(15.0));
  EXPECT_EQ(bank.size(), 2U);
}

TEST(HeadingFilter, RawGateKeepsTheFramesOwnHeadingNearTheFilteredOne) {
  HeadingFilterConfig cfg = enabled_config();
  cfg.raw_gate_rad = deg_to_rad(30.0);
  HeadingFilterBank bank(cfg);
  for (int i = 0; i < 30; ++i) bank.update(7, i * kFrameNs, raw_of(deg_to_rad(40.0)), 0.5, 1.0);
  // 10 deg off the filtered heading: the raw one is reported.
  FilteredHeading near = bank.update(7, 30 * kFrameNs, raw_of(deg_to_rad(50.0)), 0.5, 1.0);
  EXPECT_EQ(near.source, HeadingSource::kRaw);
  EXPECT_NEAR(rad_to_deg(near.rel_heading_rad), 50.0, 1e-9);
  EXPECT_NEAR(near.abs_heading_rad, wrap_angle(deg_to_rad(50.0) + 0.5), 1e-9);
  // A front/back flip: the filtered one.
  FilteredHeading flip = bank.update(7, 31 * kFrameNs, raw_of(deg_to_rad(-140.0)), 0.5, 1.0);
  EXPECT_EQ(flip.source, HeadingSource::kFiltered);
  EXPECT_LT(rad_to_deg(angle_distance(flip.rel_heading_rad, deg_to_rad(40.0))), 15.0);
}

TEST(HeadingFilter, ConfigParsedAndRangeChecked) {
  const auto parse = [](const std::string& yaml) {
    return parse_heading_filter_config(config::Map::load_string(yaml, "f.yaml"));
  };
  const HeadingFilterConfig d = parse("{}");
  EXPECT_TRUE(d.enabled);  // as shipped
  EXPECT_EQ(d.bins, 72);
  const HeadingFilterConfig c =
      parse("enabled: false\nbins: 36\nturn_rate_std_rad_s: 1.5\nreset_rate_per_s: 0.2\n"
            "likelihood_floor: 0.05\nhalf_window_rad: 0.5\nmax_dt_s: 2\n"
            "class_kernel_std_rad: 0.3\nraw_gate_rad: 0.4\n");
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.bins, 36);
  EXPECT_DOUBLE_EQ(c.turn_rate_std_rad_s, 1.5);
  EXPECT_DOUBLE_EQ(c.likelihood_floor, 0.05);
  EXPECT_DOUBLE_EQ(c.class_kernel_std_rad, 0.3);
  EXPECT_DOUBLE_EQ(c.raw_gate_rad, 0.4);
  EXPECT_THROW(parse("bins: 4\n"), config::ConfigError);
  EXPECT_THROW(parse("likelihood_floor: 2\n"), config::ConfigError);
  try {
    parse("turn_rate_deg_s: 3\n");
    FAIL() << "unknown key accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("turn_rate_deg_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twinsight::heading
