#include "twinsight/metrics/mot_io.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace twinsight::metrics {

std::vector<MotRow> parse_mot(const std::string& text, const std::string& name) {
  std::vector<MotRow> rows;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    for (char& c : line) {
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    }
    std::istringstream ls(line);
    std::vector<double> v;
    double x = 0.0;
    while (ls >> x) v.push_back(x);
    if (!ls.eof()) {
      throw MotIoError(name + ":" + std::to_string(line_no) + ": not a number in '" + line + "'");
    }
    if (v.empty()) continue;
    if (v.size() < 6) {
      throw MotIoError(name + ":" + std::to_string(line_no) +
                       ": expected at least 6 columns, got " + std::to_string(v.size()));
    }
    MotRow r;
    r.frame = static_cast<int>(v[0]);
    r.id = static_cast<int>(v[1]);
    r.left_px = v[2];
    r.top_px = v[3];
    r.width_px = v[4];
    r.height_px = v[5];
    if (v.size() > 6) r.conf = v[6];
    if (v.size() > 7) r.object_class = static_cast<int>(v[7]);
    if (v.size() > 8) r.visibility = v[8];
    r.columns = static_cast<int>(v.size());
    if (r.frame < 0 || r.width_px < 0.0 || r.height_px < 0.0) {
      throw MotIoError(name + ":" + std::to_string(line_no) +
                       ": negative frame or box size in '" + line + "'");
    }
    rows.push_back(r);
  }
  return rows;
}

std::vector<MotRow> read_mot_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw MotIoError(path + ": cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_mot(ss.str(), path);
}

std::string format_mot(const std::vector<MotRow>& rows) {
  std::string out;
  char buf[256];
  for (const MotRow& r : rows) {
    std::snprintf(buf, sizeof(buf), "%d,%d,%.3f,%.3f,%.3f,%.3f,%.6g,-1,-1,-1\n", r.frame, r.id,
                  r.left_px, r.top_px, r.width_px, r.height_px, r.conf);
    out += buf;
  }
  return out;
}

void write_mot_file(const std::string& path, const std::vector<MotRow>& rows) {
  std::ofstream f(path);
  if (!f) throw MotIoError(path + ": cannot open for writing");
  f << format_mot(rows);
  if (!f) throw MotIoError(path + ": write failed");
}

GtFormat detect_gt_format(const std::vector<MotRow>& gt) {
  if (gt.empty()) return GtFormat::kMot15;
  for (const MotRow& r : gt) {
    if (r.columns != 9) return GtFormat::kMot15;
  }
  return GtFormat::kMot16;
}

}  // namespace twinsight::metrics
