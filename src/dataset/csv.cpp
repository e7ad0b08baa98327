#include "twinsight/dataset/csv.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace twinsight::dataset {
namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    std::size_t start = 0;
    while (start < cell.size() && cell[start] == ' ') ++start;
    out.push_back(cell.substr(start));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

CsvTable CsvTable::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

CsvTable CsvTable::parse(const std::string& text, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  std::size_t width = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    auto cells = split(line);
    if (width == 0) {
      width = cells.size();
      for (std::size_t i = 0; i < cells.size(); ++i) t.columns_[cells[i]] = i;
      continue;
    }
    if (cells.size() != width) {
      throw std::runtime_error(name + ": line " + std::to_string(line_no) + ": " +
                               std::to_string(cells.size()) + " cells, header has " +
                               std::to_string(width));
    }
    t.cells_.push_back(std::move(cells));
  }
  if (width == 0) throw std::runtime_error(name + ": empty file (no header line)");
  return t;
}

bool CsvTable::has_column(const std::string& column) const { return columns_.count(column) > 0; }

std::size_t CsvTable::index(const std::string& column) const {
  const auto it = columns_.find(column);
  if (it == columns_.end()) throw std::runtime_error(name_ + ": no column '" + column + "'");
  return it->second;
}

const std::string& CsvTable::text(std::size_t row, const std::string& column) const {
  return cells_.at(row).at(index(column));
}

double CsvTable::number(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(name_ + ": data row " + std::to_string(row + 1) + ", column '" +
                           column + "': not a number: '" + s + "'");
}

long long CsvTable::integer(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw std::runtime_error(name_ + ": data row " + std::to_string(row + 1) + ", column '" +
                             column + "': not an integer: '" + s + "'");
  }
  return v;
}

}  // namespace twinsight::dataset
