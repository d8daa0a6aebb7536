#include "core/io_weights.hpp"

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io_csv.hpp"
#include "core/io_text.hpp"

namespace fg {

Weights read_weights_csv(const std::filesystem::path& path) {
  const CsvTable table = read_numeric_csv(path);
  const int frame_column = table.find_column("frame");
  if (frame_column != 0) {
    throw InputError(file_line(path, 1) + ": the first column must be 'frame' (found '" +
                     (table.columns.empty() ? std::string() : table.columns[0]) + "')");
  }
  Weights weights;
  weights.shape_names.assign(table.columns.begin() + 1, table.columns.end());
  weights.frame_numbers = table.integer_column(0, path);
  weights.W = table.values.rightCols(table.values.cols() - 1);
  return weights;
}

void write_weights_csv(const std::filesystem::path& path, const Weights& weights) {
  if (static_cast<size_t>(weights.W.cols()) != weights.shape_names.size() ||
      static_cast<size_t>(weights.W.rows()) != weights.frame_numbers.size()) {
    throw InputError(path.string() + ": weights are " + std::to_string(weights.W.rows()) + "×" +
                     std::to_string(weights.W.cols()) + " but there are " +
                     std::to_string(weights.frame_numbers.size()) + " frame numbers and " +
                     std::to_string(weights.shape_names.size()) + " shape names");
  }
  if (!weights.W.allFinite())
    throw InputError(path.string() + ": refusing to write NaN or infinite weights");
  std::string out = "frame";
  for (const std::string& name : weights.shape_names) {
    if (name.find_first_of(",\"\n\r") != std::string::npos)
      throw InputError(path.string() + ": shape name '" + name + "' cannot be a CSV column");
    out += ',';
    out += name;
  }
  out += '\n';
  for (Eigen::Index f = 0; f < weights.W.rows(); ++f) {
    out += std::to_string(weights.frame_numbers[static_cast<size_t>(f)]);
    for (Eigen::Index k = 0; k < weights.W.cols(); ++k) {
      out += ',';
      append_double(out, weights.W(f, k));
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace fg
