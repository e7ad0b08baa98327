#include "twinsight/metrics/mot_layout.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "twinsight/metrics/mot_io.hpp"

namespace twinsight::metrics {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw MotIoError(path + ": cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Key (lower case) -> value of the [Sequence] section.
std::map<std::string, std::string> sequence_section(const std::string& text,
                                                    const std::string& name) {
  std::map<std::string, std::string> keys;
  std::istringstream in(text);
  std::string raw;
  std::string section;
  bool seen = false;
  for (int line_no = 1; std::getline(in, raw); ++line_no) {
    const std::string line = trim(raw);
    if (line.empty() || line[0] == ';' || line[0] == '#') continue;
    const std::string where = name + ":" + std::to_string(line_no);
    if (line.front() == '[' && line.back() == ']') {
      section = lower(trim(line.substr(1, line.size() - 2)));
      seen = seen || section == "sequence";
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || trim(line.substr(0, eq)).empty()) {
      throw MotIoError(where + ": expected '[section]' or 'key=value', got '" + line + "'");
    }
    if (section != "sequence") continue;
    const std::string key = lower(trim(line.substr(0, eq)));
    if (!keys.emplace(key, trim(line.substr(eq + 1))).second) {
      throw MotIoError(where + ": duplicate key '" + trim(line.substr(0, eq)) + "'");
    }
  }
  if (!seen) throw MotIoError(name + ": no [Sequence] section");
  return keys;
}

const std::string* find_key(const std::map<std::string, std::string>& keys,
                            const std::string& key) {
  const auto it = keys.find(lower(key));
  return it == keys.end() ? nullptr : &it->second;
}

const std::string& required_key(const std::map<std::string, std::string>& keys,
                                const std::string& key, const std::string& name) {
  const std::string* v = find_key(keys, key);
  if (v == nullptr) throw MotIoError(name + ": missing key '" + key + "' in [Sequence]");
  return *v;
}

int positive_int(const std::string& value, const std::string& key, const std::string& name) {
  int v = 0;
  const char* end = value.data() + value.size();
  const auto [p, ec] = std::from_chars(value.data(), end, v);
  if (ec != std::errc() || p != end || v <= 0) {
    throw MotIoError(name + ": key '" + key + "': expected an integer > 0, got '" + value + "'");
  }
  return v;
}

double positive_real(const std::string& value, const std::string& key, const std::string& name) {
  double v = 0.0;
  const char* end = value.data() + value.size();
  const auto [p, ec] = std::from_chars(value.data(), end, v);
  if (ec != std::errc() || p != end || !(v > 0.0) || v > 1e6) {
    throw MotIoError(name + ": key '" + key + "': expected a number > 0, got '" + value + "'");
  }
  return v;
}

}  // namespace

SeqInfo parse_seqinfo(const std::string& text, const std::string& name) {
  const std::map<std::string, std::string> keys = sequence_section(text, name);
  SeqInfo info;
  if (const std::string* v = find_key(keys, "name")) info.name = *v;
  info.frame_rate_hz = positive_real(required_key(keys, "frameRate", name), "frameRate", name);
  info.width_px = positive_int(required_key(keys, "imWidth", name), "imWidth", name);
  info.height_px = positive_int(required_key(keys, "imHeight", name), "imHeight", name);
  if (const std::string* v = find_key(keys, "seqLength")) {
    info.length_frames = positive_int(*v, "seqLength", name);
  }
  return info;
}

SeqInfo read_seqinfo(const std::string& path) { return parse_seqinfo(read_text(path), path); }

std::vector<std::string> parse_seqmap(const std::string& text, const std::string& name) {
  std::vector<std::string> seqs;
  std::istringstream in(text);
  std::string raw;
  bool first = true;
  while (std::getline(in, raw)) {
    std::string field = trim(raw.substr(0, raw.find_first_of(",; \t")));
    if (field.empty()) continue;
    const bool header = first && lower(field) == "name";
    first = false;
    if (!header) seqs.push_back(field);
  }
  if (seqs.empty()) throw MotIoError(name + ": no sequence listed");
  return seqs;
}

std::vector<std::string> read_seqmap(const std::string& path) {
  return parse_seqmap(read_text(path), path);
}

namespace {

/// The names of `seqmap_path` when not empty, else of every folder of `root`
/// holding the file `inner` (e.g. gt/gt.txt), sorted.
std::vector<std::string> sequence_names(const std::string& root, const std::string& seqmap_path,
                                        const fs::path& inner) {
  if (!seqmap_path.empty()) return read_seqmap(seqmap_path);
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (fs::is_regular_file(e.path() / inner)) names.push_back(e.path().filename().string());
  }
  if (ec) throw MotIoError(root + ": cannot list (" + ec.message() + ")");
  std::sort(names.begin(), names.end());
  if (names.empty()) throw MotIoError(root + ": no SEQ/" + inner.string() + " in it");
  return names;
}

void require_file(const std::string& path, const std::string& what) {
  if (!fs::is_regular_file(path)) throw MotIoError(path + ": no such file" + what);
}

}  // namespace

std::vector<SequenceFiles> list_sequences(const std::string& gt_root, const std::string& res_root,
                                          const std::string& seqmap_path) {
  std::vector<SequenceFiles> out;
  for (const std::string& n : sequence_names(gt_root, seqmap_path, fs::path("gt") / "gt.txt")) {
    SequenceFiles f{n, (fs::path(gt_root) / n / "gt" / "gt.txt").string(),
                    (fs::path(res_root) / (n + ".txt")).string()};
    require_file(f.gt_path, "");
    require_file(f.result_path, " (result of sequence " + n + ")");
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<TrackingFiles> list_tracking_sequences(const std::string& root,
                                                   const std::string& res_root,
                                                   const std::string& seqmap_path) {
  std::vector<TrackingFiles> out;
  for (const std::string& n : sequence_names(root, seqmap_path, fs::path("det") / "det.txt")) {
    const fs::path seq = fs::path(root) / n;
    TrackingFiles f{n, (seq / "det" / "det.txt").string(), (seq / "seqinfo.ini").string(),
                    (fs::path(res_root) / (n + ".txt")).string()};
    require_file(f.det_path, " (detections of sequence " + n + ")");
    require_file(f.seqinfo_path, " (frame rate and image size of sequence " + n + ")");
    out.push_back(std::move(f));
  }
  return out;
}

std::string seqinfo_beside(const std::string& det_path) {
  const fs::path det(det_path);
  if (det.filename() != "det.txt" || det.parent_path().filename() != "det") return {};
  const fs::path ini = det.parent_path().parent_path() / "seqinfo.ini";
  return fs::is_regular_file(ini) ? ini.string() : std::string();
}

}  // namespace twinsight::metrics
