// Plots of a soak run (scripts/soak): reads DIR/soak.csv and
// DIR/latency_hist.csv and writes fps.png, rss.png, latency_hist.png and
// latency_over_time.png into DIR. Used by `twinsight plot-soak --dir DIR`.
// Thread-compatible.
//
// soak.csv header, exactly:
//   t_s,rss_kib,fps_in,fps_out,drops_total,latency_p50_ms,latency_p99_ms,latency_max_ms
// latency_hist.csv header, exactly:
//   bin_lo_ms,bin_hi_ms,count
#pragma once
#include <string>
#include <vector>

#include "twinsight/core/status.hpp"
#include "twinsight/plot/histogram.hpp"

namespace twinsight::plot {

inline constexpr const char* kSoakHeader =
    "t_s,rss_kib,fps_in,fps_out,drops_total,latency_p50_ms,latency_p99_ms,latency_max_ms";
inline constexpr const char* kLatencyHistHeader = "bin_lo_ms,bin_hi_ms,count";

/// One row of soak.csv.
struct SoakSample {
  double t_s = 0.0;          ///< Since the soak started.
  double rss_kib = 0.0;      ///< Resident set size of the daemon.
  double fps_in = 0.0;       ///< Frames captured per second.
  double fps_out = 0.0;      ///< Frames processed per second.
  double drops_total = 0.0;  ///< Frames dropped so far.
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0, latency_max_ms = 0.0;
};

/// Parse errors throw std::runtime_error "FILE:LINE:COLUMN: what" (1-based; COLUMN
/// is the CSV field), or "FILE:LINE: what" for a wrong header or field count.
std::vector<SoakSample> parse_soak_csv(const std::string& text, const std::string& name);
std::vector<Bin> parse_latency_hist_csv(const std::string& text, const std::string& name);
/// Same, from files (a missing file is "FILE: cannot open file").
std::vector<SoakSample> read_soak_csv(const std::string& path);
std::vector<Bin> read_latency_hist_csv(const std::string& path);

struct SoakPlots {
  std::vector<std::string> written;  ///< Paths of the PNGs written.
};

/// Reads both CSVs of `dir` and writes the four PNGs there. Throws
/// std::runtime_error on a bad or missing CSV; returns kIoError when a PNG
/// cannot be written.
Status write_soak_plots(const std::string& dir, SoakPlots& out);

}  // namespace twinsight::plot
