// A numeric CSV table: one header row of column names, then rows of finite numbers. The common
// reader under weights CSV, ARKit captures and marker mocap CSV.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace fg {

struct CsvTable {
  std::vector<std::string> columns;  // #C header names, in file order
  Eigen::MatrixXd values;            // #R×#C, row r is data line lines[r]
  std::vector<int> lines;            // #R 1-based line numbers (for messages)

  // Column index of `name`, or -1.
  int find_column(const std::string& name) const;
  // Column c as integers; throws InputError naming `path` and the line if a value is not one.
  std::vector<int> integer_column(int c, const std::filesystem::path& path) const;
};

// Reads a comma-separated file (blank lines skipped; a UTF-8 byte-order mark is ignored). Throws
// InputError naming the file and line on a missing file, an empty or duplicated column name, a row
// with the wrong number of fields, a non-numeric or non-finite value, or no data rows.
// `empty_as_nan`: an empty field reads as NaN instead (marker mocap: a gap).
CsvTable read_numeric_csv(const std::filesystem::path& path, bool empty_as_nan = false);

}  // namespace fg
