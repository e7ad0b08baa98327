// Fixed-bin histogram of non-negative values (e.g. latencies in ms): `bins` bins of equal
// width from 0, one overflow bin above, and the exact count, sum and maximum. Adding is O(1)
// and never allocates, so it fits a hot path. Percentiles are read from the bins: accurate to
// one bin width, never below the true value (the bin's upper edge), capped at the maximum.
// Plain value type; thread-compatible (owned by the thread that records into it).
#pragma once
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace twinsight {

class Histogram {
 public:
  /// Throws std::invalid_argument unless bin_width > 0 (finite) and bins >= 1.
  Histogram(double bin_width, std::size_t bins);

  /// Adds one value. Negative values count in the first bin (as 0); NaN is not counted but
  /// tallied in rejected().
  void add(double value);
  /// Adds another histogram's counts. Throws std::invalid_argument when the layouts differ.
  void merge(const Histogram& other);
  /// Forgets every value (keeps the layout).
  void reset();

  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] std::uint64_t rejected() const { return rejected_; }
  [[nodiscard]] double max() const { return max_; }  ///< 0 when empty.
  [[nodiscard]] double mean() const;                  ///< 0 when empty.
  /// The q-quantile, q in [0, 1] (clamped): the upper edge of the bin holding the
  /// ceil(q * count)-th smallest value, at most max(); values in the overflow bin give max().
  /// 0 when empty.
  [[nodiscard]] double percentile(double q) const;

  [[nodiscard]] double bin_width() const { return width_; }
  /// Regular bins plus the overflow bin.
  [[nodiscard]] std::size_t bin_count() const { return counts_.size(); }
  [[nodiscard]] std::uint64_t bin(std::size_t i) const { return counts_.at(i); }
  [[nodiscard]] double bin_lo(std::size_t i) const;
  /// Upper edge; +infinity for the overflow bin.
  [[nodiscard]] double bin_hi(std::size_t i) const;

 private:
  double width_;
  std::vector<std::uint64_t> counts_;  // bins + overflow
  std::uint64_t count_ = 0;
  std::uint64_t rejected_ = 0;
  double sum_ = 0.0;
  double max_ = 0.0;
};

/// Writes "bin_lo_<unit>,bin_hi_<unit>,count" and one row per bin (the overflow bin's upper
/// edge is "inf"). `skip_empty` leaves out bins with count 0. Returns false when the stream
/// fails.
bool write_histogram_csv(const Histogram& h, const std::string& unit, std::ostream& out,
                         bool skip_empty = false);
/// The same into the file at `path`, written to `path`.tmp and renamed into place. Returns ""
/// on success, else an error naming the file.
std::string write_histogram_csv_file(const Histogram& h, const std::string& unit,
                                     const std::string& path, bool skip_empty = false);

}  // namespace twinsight
