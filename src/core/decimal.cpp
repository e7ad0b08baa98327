#include "twinsight/core/decimal.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace twinsight {
namespace {

double reparsed(const char* format, int precision, double v) {
  if (!std::isfinite(v)) return v;
  char buf[400];  // "%.17f" of DBL_MAX has 327 characters
  std::snprintf(buf, sizeof buf, format, precision, v);
  return std::strtod(buf, nullptr);
}

}  // namespace

double round_decimals(double v, int decimals) { return reparsed("%.*f", decimals, v); }

double round_significant(double v, int digits) { return reparsed("%.*g", digits, v); }

}  // namespace twinsight
