// Minimal CSV reading by column name (files with a header line, plain
// decimal numbers, no quoting). Pure; thread-compatible.
#pragma once
#include <string>
#include <unordered_map>
#include <vector>

namespace twinsight::dataset {

/// A parsed CSV file. Errors throw std::runtime_error naming file, line and column.
class CsvTable {
 public:
  static CsvTable load(const std::string& path);
  static CsvTable parse(const std::string& text, const std::string& name);

  [[nodiscard]] std::size_t rows() const { return cells_.size(); }
  [[nodiscard]] bool has_column(const std::string& column) const;
  [[nodiscard]] double number(std::size_t row, const std::string& column) const;
  [[nodiscard]] long long integer(std::size_t row, const std::string& column) const;
  [[nodiscard]] const std::string& text(std::size_t row, const std::string& column) const;

 private:
  [[nodiscard]] std::size_t index(const std::string& column) const;
  std::string name_;
  std::unordered_map<std::string, std::size_t> columns_;
  std::vector<std::vector<std::string>> cells_;
};

}  // namespace twinsight::dataset
