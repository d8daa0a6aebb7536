// A per-vertex weight mask (a "weight map"): which target vertices a dense fit sees, and how
// much. The file is text, one weight per vertex in vertex order, one per line; blank lines and
// lines starting with '#' are skipped. Weights are finite and ≥ 0 (0 leaves a vertex out of the
// fit, 1 is a plain vertex, 2 counts it twice), and at least one is above 0.
#pragma once

#include <Eigen/Core>
#include <filesystem>

namespace fg {

// Reads the mask for a mesh of `num_vertices` vertices: #V weights. Throws InputError naming the
// file (and the line) on a bad number, a negative or non-finite weight, a count other than
// `num_vertices`, or no weight above 0.
Eigen::VectorXd read_vertex_mask(const std::filesystem::path& path, int num_vertices);

// Writes one weight per line (shortest exact digits), atomically.
void write_vertex_mask(const std::filesystem::path& path, const Eigen::VectorXd& weights);

}  // namespace fg
