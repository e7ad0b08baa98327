#include "twinsight/plot/soak.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "twinsight/dataset/csv.hpp"
#include "twinsight/plot/png.hpp"
#include "twinsight/plot/xy_chart.hpp"

namespace twinsight::plot {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split_header(const std::string& header) {
  std::vector<std::string> cols;
  std::stringstream ss(header);
  std::string c;
  while (std::getline(ss, c, ',')) cols.push_back(c);
  return cols;
}

// A validated CSV: the header matches exactly, every field is a finite number.
// rows[i][j] = field j of data row i; line_of[i] = its 1-based line number.
struct NumericCsv {
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> line_of;
};

NumericCsv parse_numeric(const std::string& text, const std::string& name,
                         const std::string& header, std::size_t inf_col = static_cast<std::size_t>(-1)) {
  // Line numbers of the non-empty lines, as CsvTable counts them.
  std::vector<std::size_t> lines;
  std::string first;
  {
    std::istringstream in(text);
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty() || line == "\r") continue;
      if (lines.empty() && first.empty()) {
        first = line;
        if (!first.empty() && first.back() == '\r') first.pop_back();
        lines.push_back(n);
        continue;
      }
      lines.push_back(n);
    }
  }
  if (lines.empty())
    throw std::runtime_error(name + ": empty file (expected header '" + header + "')");
  if (first != header) {
    throw std::runtime_error(name + ":" + std::to_string(lines.front()) + ": header is '" + first +
                             "', expected exactly '" + header + "'");
  }
  const dataset::CsvTable t = dataset::CsvTable::parse(text, name);  // field counts per line
  const std::vector<std::string> cols = split_header(header);
  NumericCsv out;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::size_t line = lines[r + 1];
    std::vector<double> row;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const std::string& s = t.text(r, cols[c]);
      double v = 0.0;
      std::size_t used = 0;
      bool ok = false;
      try {
        v = std::stod(s, &used);
        ok = used == s.size() && (std::isfinite(v) || (c == inf_col && v > 0.0));
      } catch (const std::exception&) {
      }
      if (!ok) {
        throw std::runtime_error(name + ":" + std::to_string(line) + ":" + std::to_string(c + 1) +
                                 ": column '" + cols[c] + "': not a finite number: '" + s + "'");
      }
      row.push_back(v);
    }
    out.rows.push_back(std::move(row));
    out.line_of.push_back(line);
  }
  if (out.rows.empty()) throw std::runtime_error(name + ": no data rows after the header");
  return out;
}

[[noreturn]] void fail_at(const std::string& name, std::size_t line, std::size_t col,
                          const std::string& column, const std::string& what) {
  throw std::runtime_error(name + ":" + std::to_string(line) + ":" + std::to_string(col) +
                           ": column '" + column + "': " + what);
}

XyChart time_chart(const std::string& title, const std::string& y_label) {
  XyChart c;
  c.title = title;
  c.x.label = "time since start (s)";
  c.y.label = y_label;
  c.y.include_zero = true;
  return c;
}

}  // namespace

std::vector<SoakSample> parse_soak_csv(const std::string& text, const std::string& name) {
  const NumericCsv csv = parse_numeric(text, name, kSoakHeader);
  std::vector<SoakSample> out;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& r = csv.rows[i];
    for (std::size_t c = 1; c < r.size(); ++c) {
      if (r[c] < 0.0)
        fail_at(name, csv.line_of[i], c + 1, split_header(kSoakHeader)[c], "negative");
    }
    out.push_back({r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7]});
  }
  return out;
}

std::vector<Bin> parse_latency_hist_csv(const std::string& text, const std::string& name) {
  const NumericCsv csv = parse_numeric(text, name, kLatencyHistHeader, 1);
  std::vector<Bin> out;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& r = csv.rows[i];
    double hi = r[1];
    if (std::isinf(hi)) {
      // The daemon's overflow bin [lo, inf): only as the last row; drawn one bin width wide.
      if (i + 1 != csv.rows.size() || i == 0)
        fail_at(name, csv.line_of[i], 2, "bin_hi_ms", "inf is allowed only in the last row");
      hi = r[0] + (csv.rows[i - 1][1] - csv.rows[i - 1][0]);
    }
    if (hi <= r[0]) fail_at(name, csv.line_of[i], 2, "bin_hi_ms", "not above bin_lo_ms");
    if (r[2] < 0.0) fail_at(name, csv.line_of[i], 3, "count", "negative");
    out.push_back({r[0], hi, r[2]});
  }
  return out;
}

std::vector<SoakSample> read_soak_csv(const std::string& path) {
  return parse_soak_csv(slurp(path), path);
}

std::vector<Bin> read_latency_hist_csv(const std::string& path) {
  return parse_latency_hist_csv(slurp(path), path);
}

Status write_soak_plots(const std::string& dir, SoakPlots& out) {
  const std::vector<SoakSample> s = read_soak_csv(dir + "/soak.csv");
  const std::vector<Bin> hist = read_latency_hist_csv(dir + "/latency_hist.csv");
  std::vector<double> t, fin, fout, rss, p50, p99, pmax;
  for (const auto& x : s) {
    t.push_back(x.t_s);
    fin.push_back(x.fps_in);
    fout.push_back(x.fps_out);
    rss.push_back(x.rss_kib / 1024.0);
    p50.push_back(x.latency_p50_ms);
    p99.push_back(x.latency_p99_ms);
    pmax.push_back(x.latency_max_ms);
  }
  char buf[256];
  std::snprintf(buf, sizeof(buf), "Frame rate (%zu samples, %.0f frames dropped in all)", s.size(),
                s.back().drops_total);
  XyChart fps = time_chart(buf, "frames per second");
  fps.series = {{"captured (fps_in)", SeriesKind::kLine, t, fin, palette(0), 2, 2},
                {"processed (fps_out)", SeriesKind::kLine, t, fout, palette(1), 2, 2}};

  std::snprintf(buf, sizeof(buf), "Resident memory (start %.1f MiB, end %.1f MiB, peak %.1f MiB)",
                rss.front(), rss.back(), *std::max_element(rss.begin(), rss.end()));
  XyChart mem = time_chart(buf, "RSS (MiB)");
  mem.series = {{"", SeriesKind::kLine, t, rss, palette(0), 2, 2}};

  XyChart lat =
      time_chart("Frame latency per sample (p50, p99 and max of each window)", "latency (ms)");
  lat.series = {{"p50", SeriesKind::kLine, t, p50, palette(0), 2, 2},
                {"p99", SeriesKind::kLine, t, p99, palette(1), 2, 2},
                {"max", SeriesKind::kLine, t, pmax, palette(3), 1, 2}};

  double total = 0.0;
  for (const auto& b : hist) total += b.count;
  const double q50 = bin_quantile(hist, 0.5), q99 = bin_quantile(hist, 0.99);
  HistogramChart h;
  std::snprintf(buf, sizeof(buf), "Latency histogram (%.0f frames)", total);
  h.title = buf;
  h.x.label = "latency (ms)";
  h.y.label = "frames";
  h.bins = hist;
  char m50[64], m99[64];
  std::snprintf(m50, sizeof(m50), "p50 %.2f ms", q50);
  std::snprintf(m99, sizeof(m99), "p99 %.2f ms", q99);
  h.markers = {{RefLineKind::kVertical, q50, m50, palette(2)},
               {RefLineKind::kVertical, q99, m99, palette(3)}};

  const std::pair<std::string, cv::Mat> files[] = {{dir + "/fps.png", render(fps)},
                                                   {dir + "/rss.png", render(mem)},
                                                   {dir + "/latency_hist.png", render(h)},
                                                   {dir + "/latency_over_time.png", render(lat)}};
  for (const auto& [path, img] : files) {
    const Status st = save_png(img, path);
    if (!st.is_ok()) return st;
    out.written.push_back(path);
  }
  return Status::ok();
}

}  // namespace twinsight::plot
