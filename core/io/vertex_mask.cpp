#include "core/io/vertex_mask.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/text.hpp"

namespace fg {

Eigen::VectorXd read_vertex_mask(const std::filesystem::path& path, int num_vertices) {
  const std::string text = read_file(path);
  std::vector<double> weights;
  int line_number = 0;
  for (std::string_view line : split_lines(text)) {
    ++line_number;
    if (is_blank(line)) continue;
    const std::vector<std::string_view> fields = split_fields(line, ',');
    if (!fields.empty() && !fields[0].empty() && fields[0][0] == '#') continue;
    double w = 0.0;
    if (fields.size() != 1 || !parse_double(fields[0], w))
      throw InputError(file_line(path, line_number) + ": '" + std::string(line) +
                       "' is not a weight (one number per line, per vertex)");
    if (!std::isfinite(w) || w < 0.0)
      throw InputError(file_line(path, line_number) + ": weight " + std::string(fields[0]) +
                       " must be finite and >= 0");
    weights.push_back(w);
  }
  if (static_cast<int>(weights.size()) != num_vertices)
    throw InputError(path.string() + ": " + std::to_string(weights.size()) +
                     " weights, but the mesh has " + std::to_string(num_vertices) +
                     " vertices (one weight per vertex, in vertex order)");
  const Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(weights.data(), num_vertices);
  if (num_vertices == 0 || !(out.maxCoeff() > 0.0))
    throw InputError(path.string() + ": every weight is 0: the fit would see no vertex");
  return out;
}

void write_vertex_mask(const std::filesystem::path& path, const Eigen::VectorXd& weights) {
  std::string text;
  for (Eigen::Index v = 0; v < weights.size(); ++v) {
    append_double(text, weights[v]);
    text += '\n';
  }
  write_file_atomically(path, text);
}

}  // namespace fg
