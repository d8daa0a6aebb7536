#include "core/io/csv.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/text.hpp"

namespace fg {

int CsvTable::find_column(const std::string& name) const {
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return static_cast<int>(c);
  return -1;
}

std::vector<int> CsvTable::integer_column(int c, const std::filesystem::path& path) const {
  std::vector<int> out(static_cast<size_t>(values.rows()));
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    const double v = values(r, c);
    if (v != std::round(v) || std::abs(v) > 1e9) {
      throw InputError(file_line(path, lines[static_cast<size_t>(r)]) + ": column '" +
                       columns[static_cast<size_t>(c)] + "' must hold an integer, not " +
                       std::to_string(v));
    }
    out[static_cast<size_t>(r)] = static_cast<int>(v);
  }
  return out;
}

CsvTable read_numeric_csv(const std::filesystem::path& path, bool empty_as_nan) {
  std::string text = read_file(path);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  const std::vector<std::string_view> lines = split_lines(text);
  size_t header = 0;
  while (header < lines.size() && is_blank(lines[header])) ++header;
  if (header == lines.size()) throw InputError(path.string() + ": empty CSV file");

  CsvTable table;
  std::set<std::string> seen;
  for (const std::string_view name : split_fields(lines[header], ',')) {
    if (name.empty()) {
      throw InputError(file_line(path, static_cast<int>(header) + 1) + ": column " +
                       std::to_string(table.columns.size() + 1) + " has no name");
    }
    if (!seen.insert(std::string(name)).second) {
      throw InputError(file_line(path, static_cast<int>(header) + 1) + ": column '" +
                       std::string(name) + "' appears twice");
    }
    table.columns.emplace_back(name);
  }
  const size_t width = table.columns.size();

  std::vector<double> data;
  data.reserve((lines.size() - header) * width);
  for (size_t l = header + 1; l < lines.size(); ++l) {
    if (is_blank(lines[l])) continue;
    const int line_number = static_cast<int>(l) + 1;
    const std::vector<std::string_view> fields = split_fields(lines[l], ',');
    if (fields.size() != width) {
      throw InputError(file_line(path, line_number) + ": " + std::to_string(fields.size()) +
                       " fields where the header has " + std::to_string(width));
    }
    for (size_t c = 0; c < width; ++c) {
      double value = 0.0;
      if (empty_as_nan && fields[c].empty()) {
        data.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      if (!parse_double(fields[c], value)) {
        throw InputError(file_line(path, line_number) + ": column '" + table.columns[c] +
                         "': cannot read '" + std::string(fields[c]) + "' as a number");
      }
      if (!std::isfinite(value)) {
        throw InputError(file_line(path, line_number) + ": column '" + table.columns[c] +
                         "' is NaN or infinite");
      }
      data.push_back(value);
    }
    table.lines.push_back(line_number);
  }
  if (table.lines.empty()) throw InputError(path.string() + ": the CSV file has no data rows");
  const auto rows = static_cast<Eigen::Index>(table.lines.size());
  table.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          data.data(), rows, static_cast<Eigen::Index>(width));
  return table;
}

}  // namespace fg
