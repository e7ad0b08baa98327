#include "twinsight/core/histogram.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace twinsight {

Histogram::Histogram(double bin_width, std::size_t bins) : width_(bin_width) {
  if (!(bin_width > 0.0) || !std::isfinite(bin_width)) {
    throw std::invalid_argument("Histogram: bin_width must be finite and > 0");
  }
  if (bins < 1) throw std::invalid_argument("Histogram: needs at least one bin");
  counts_.assign(bins + 1, 0);
}

void Histogram::add(double value) {
  if (std::isnan(value)) {
    ++rejected_;
    return;
  }
  const double v = std::max(value, 0.0);
  const std::size_t regular = counts_.size() - 1;
  const double idx = std::floor(v / width_);
  const std::size_t i =
      idx >= static_cast<double>(regular) ? regular : static_cast<std::size_t>(idx);
  ++counts_[i];
  ++count_;
  sum_ += v;
  max_ = std::max(max_, v);
}

void Histogram::merge(const Histogram& other) {
  if (other.width_ != width_ || other.counts_.size() != counts_.size()) {
    throw std::invalid_argument("Histogram::merge: different bin layouts");
  }
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  count_ += other.count_;
  rejected_ += other.rejected_;
  sum_ += other.sum_;
  max_ = std::max(max_, other.max_);
}

void Histogram::reset() {
  std::fill(counts_.begin(), counts_.end(), 0);
  count_ = 0;
  rejected_ = 0;
  sum_ = 0.0;
  max_ = 0.0;
}

double Histogram::mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }

double Histogram::percentile(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(std::isnan(q) ? 0.0 : q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  const std::size_t regular = counts_.size() - 1;
  for (std::size_t i = 0; i < regular; ++i) {
    seen += counts_[i];
    if (seen >= rank) return std::min(bin_hi(i), max_);
  }
  return max_;
}

double Histogram::bin_lo(std::size_t i) const {
  return static_cast<double>(std::min(i, counts_.size() - 1)) * width_;
}

double Histogram::bin_hi(std::size_t i) const {
  if (i + 1 >= counts_.size()) return std::numeric_limits<double>::infinity();
  return static_cast<double>(i + 1) * width_;
}

bool write_histogram_csv(const Histogram& h, const std::string& unit, std::ostream& out,
                         bool skip_empty) {
  out << "bin_lo_" << unit << ",bin_hi_" << unit << ",count\n";
  char buf[96];
  for (std::size_t i = 0; i < h.bin_count(); ++i) {
    if (skip_empty && h.bin(i) == 0) continue;
    const double hi = h.bin_hi(i);
    if (std::isinf(hi)) {
      std::snprintf(buf, sizeof buf, "%.6g,inf,%llu\n", h.bin_lo(i),
                    static_cast<unsigned long long>(h.bin(i)));
    } else {
      std::snprintf(buf, sizeof buf, "%.6g,%.6g,%llu\n", h.bin_lo(i), hi,
                    static_cast<unsigned long long>(h.bin(i)));
    }
    out << buf;
  }
  out.flush();
  return static_cast<bool>(out);
}

std::string write_histogram_csv_file(const Histogram& h, const std::string& unit,
                                     const std::string& path, bool skip_empty) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) return path + ": cannot write (" + std::strerror(errno) + ")";
    if (!write_histogram_csv(h, unit, f, skip_empty)) return tmp + ": write failed";
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    return path + ": cannot rename " + tmp + " into place (" + err + ")";
  }
  return {};
}

}  // namespace twinsight
