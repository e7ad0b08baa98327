// gamma and G against hand-computed values (docs/identification.md, "Formulas as implemented").
#include <gtest/gtest.h>

#include <vector>

#include "twinsight/core/angle.hpp"
#include "twinsight/ident/identifier.hpp"

namespace twinsight::ident {
namespace {

struct GammaCase {
  std::vector<double> headings_rad;
  double expected;
};

TEST(HeadingGamma, MatchesHandComputedValues) {
  const GammaCase cases[] = {
      {{}, 0.5},                                    // r = 0: not r >= 2
      {{1.234}, 0.5},                               // r = 1
      {{0.0, kPi / 2}, 0.5},                        // 2/(2pi) * pi/2
      {{0.0, kPi}, 1.0},                            // opposite headings
      {{3.0, -3.0}, (2.0 * kPi - 6.0) / kPi},       // wrap around pi: d = 2pi - 6
      {{0.0, 2 * kPi / 3, -2 * kPi / 3}, 1.0},      // 3/(2pi) * 2pi/3
      {{0.0, 0.1, 2.0, -2.0}, 4.0 / kTwoPi * 0.1},  // min over all pairs
      {{0.5, 0.5}, 0.0},                            // identical headings: position decides
  };
  for (const auto& c : cases) {
    EXPECT_NEAR(heading_gamma(c.headings_rad), c.expected, 1e-12)
        << "r = " << c.headings_rad.size();
  }
}

TEST(HeadingGamma, IsClampedToUnitInterval) {
  for (int r = 2; r <= 6; ++r) {
    std::vector<double> h;
    for (int k = 0; k < r; ++k) h.push_back(wrap_angle(kTwoPi * k / r));
    const double g = heading_gamma(h);
    EXPECT_GE(g, 0.0);
    EXPECT_LE(g, 1.0);
    EXPECT_NEAR(g, 1.0, 1e-9) << "equally spaced headings give gamma = 1, r = " << r;
  }
}

struct CostCase {
  const char* name;
  std::vector<HeadingPair> pairs;
  double gamma;
  double pos_px;
  int tau;
  double expected;
};

TEST(IdentificationCost, MatchesHandComputedValues) {
  constexpr double kCmax = 1000.0;
  const CostCase cases[] = {
      // 0.5/(pi*2) * (0.1 + (2pi - 6.2)) + 0.5 * 100/1000
      {"wrap",
       {{0.1, 0.0}, {3.1, -3.1}},
       0.5,
       100.0,
       2,
       0.5 / (kPi * 2) * (0.1 + (2 * kPi - 6.2)) + 0.05},
      {"D below tau", {{0.1, 0.0}, {3.1, -3.1}}, 0.5, 100.0, 3, 2.0},
      {"no pairs", {}, 0.5, 0.0, 1, 2.0},
      // gamma = 1: heading only; pairs opposite -> 1/(pi*3) * 3pi = 1.
      {"heading only", {{0.0, kPi}, {1.0, 1.0 - kPi}, {-2.0, -2.0 + kPi}}, 1.0, 900.0, 3, 1.0},
      // gamma = 0: position only, 250/1000.
      {"position only", {{0.0, kPi}, {0.0, 1.0}}, 0.0, 250.0, 2, 0.25},
      // position ratio is clamped to 1 (distance beyond C_max).
      {"position clamp", {{0.0, 0.0}}, 0.0, 5000.0, 1, 1.0},
      // r = 1 gives gamma = 0.5: 0.5/(pi*4) * (0.2+0.2+0.4+0) + 0.5 * 0.3
      {"r=1 gamma",
       {{0.2, 0.0}, {-0.2, 0.0}, {0.0, 0.4}, {1.0, 1.0}},
       0.5,
       300.0,
       4,
       0.5 / (kPi * 4) * 0.8 + 0.15},
  };
  for (const auto& c : cases) {
    EXPECT_NEAR(identification_cost(c.pairs, c.gamma, c.pos_px, kCmax, c.tau), c.expected, 1e-12)
        << c.name;
  }
}

TEST(IdentificationCost, WeightedMeanUsesConfidences) {
  const std::vector<HeadingPair> pairs = {{0.0, 0.3, 1.0}, {0.0, 1.3, 0.0}, {0.0, -0.6, 0.5}};
  // weighted: (1*0.3 + 0.5*0.6) / 1.5 = 0.4; plain: (0.3+1.3+0.6)/3
  EXPECT_NEAR(mean_heading_error(pairs, true), 0.4, 1e-12);
  EXPECT_NEAR(mean_heading_error(pairs, false), 2.2 / 3.0, 1e-12);
  EXPECT_NEAR(identification_cost(pairs, 1.0, 0.0, 1000.0, 3, true), 0.4 / kPi, 1e-12);
  EXPECT_NEAR(identification_cost(pairs, 1.0, 0.0, 1000.0, 3, false), 2.2 / 3.0 / kPi, 1e-12);
  // All weights zero: falls back to the plain mean.
  const std::vector<HeadingPair> zero = {{0.0, 0.2, 0.0}, {0.0, 0.4, 0.0}};
  EXPECT_NEAR(mean_heading_error(zero, true), 0.3, 1e-12);
}

}  // namespace
}  // namespace twinsight::ident
