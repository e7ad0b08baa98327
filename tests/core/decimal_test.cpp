#include "twinsight/core/decimal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace twinsight {
namespace {

TEST(Decimal, RoundsToTheValueThePrintfTextReadsBackAs) {
  EXPECT_EQ(round_decimals(29.996, 2), 30.0);
  EXPECT_EQ(round_decimals(1.2345, 3), 1.234);  // 1.2345 is stored just below the tie
  EXPECT_EQ(round_decimals(-0.5004, 3), -0.5);
  EXPECT_EQ(round_decimals(1000033333 * 1e-9, 9), 1.000033333);
  EXPECT_EQ(round_significant(2.0 / 3.0, 6), 0.666667);
  EXPECT_EQ(round_significant(123456789.0, 6), 123457000.0);
  EXPECT_EQ(round_significant(1.5e-7, 6), 1.5e-7);
}

TEST(Decimal, NonFiniteValuesPassThrough) {
  EXPECT_TRUE(std::isnan(round_decimals(std::numeric_limits<double>::quiet_NaN(), 2)));
  EXPECT_EQ(round_significant(std::numeric_limits<double>::infinity(), 6),
            std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace twinsight
