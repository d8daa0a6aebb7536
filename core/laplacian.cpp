#include "core/laplacian.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace fg {
namespace {

void require_valid_triangles(const Triangles& T, Eigen::Index vertex_count) {
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      if (T(t, c) < 0 || T(t, c) >= vertex_count)
        throw InputError("T(" + std::to_string(t) + "," + std::to_string(c) + "): vertex " +
                         std::to_string(T(t, c)) + " out of range (V has " +
                         std::to_string(vertex_count) + " rows)");
}

// Twice the area of triangle t, or 0 when it counts as degenerate.
double doubled_area(const Positions& V, const Triangles& T, Eigen::Index t, double ratio) {
  const Eigen::RowVector3d a = V.row(T(t, 0)), b = V.row(T(t, 1)), c = V.row(T(t, 2));
  const double doubled = (b - a).cross(c - a).norm();
  const double longest_sq =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return 0.5 * doubled > ratio * longest_sq ? doubled : 0.0;
}

}  // namespace

Eigen::SparseMatrix<double> cotangent_laplacian(const Positions& V, const Triangles& T,
                                                const CotangentOptions& options) {
  require_valid_triangles(T, V.rows());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(12 * T.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const double doubled = doubled_area(V, T, t, options.degenerate_area_ratio);
    if (doubled == 0.0) continue;
    for (int corner = 0; corner < 3; ++corner) {
      // cot of the angle at `corner`, weighting the opposite edge (i, j).
      const int o = T(t, corner), i = T(t, (corner + 1) % 3), j = T(t, (corner + 2) % 3);
      const double dot = (V.row(i) - V.row(o)).dot(V.row(j) - V.row(o));
      const double cot = std::clamp(dot / doubled, -options.max_cotangent, options.max_cotangent);
      const double w = 0.5 * cot;
      entries.emplace_back(i, j, -w);
      entries.emplace_back(j, i, -w);
      entries.emplace_back(i, i, w);
      entries.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> L(V.rows(), V.rows());
  L.setFromTriplets(entries.begin(), entries.end());
  return L;
}

Eigen::VectorXd lumped_mass(const Positions& V, const Triangles& T) {
  require_valid_triangles(T, V.rows());
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(V.rows());
  const CotangentOptions defaults;
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const double third = doubled_area(V, T, t, defaults.degenerate_area_ratio) / 6.0;
    for (int c = 0; c < 3; ++c) mass[T(t, c)] += third;
  }
  return mass;
}

double mean_edge_length(const Positions& V, const Triangles& T) {
  require_valid_triangles(T, V.rows());
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * T.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = T(t, c), b = T(t, (c + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty()) return 0.0;
  double total = 0;
  for (const auto& [a, b] : edges) total += (V.row(a) - V.row(b)).norm();
  return total / static_cast<double>(edges.size());
}

}  // namespace fg
