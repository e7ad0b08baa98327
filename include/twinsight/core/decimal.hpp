// A figure cut to the precision it is reported with, as a double: the value the printf text of
// that precision reads back as. For JSON writers that keep a documented number of decimals while
// the JSON library prints the shortest text of the double. Pure; thread-compatible.
#pragma once

namespace twinsight {

/// The double that "%.<decimals>f" of `v` parses back to (decimals 0..17); non-finite `v` as is.
double round_decimals(double v, int decimals);
/// The double that "%.<digits>g" of `v` parses back to (digits 1..17); non-finite `v` as is.
double round_significant(double v, int digits);

}  // namespace twinsight
