// Values known at a few vertices (markers) spread over the whole surface: the harmonic
// interpolant, which minimises the cotangent Dirichlet energy xᵀLx with x fixed at the known
// vertices. Each vertex gets a smooth blend of the values near it along the surface, so a value
// at the upper lip does not leak onto the lower one as a Euclidean blend would. Vertices of a
// part with no known vertex (an eyeball, the teeth) get 0.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "core/mesh.hpp"

namespace fg {

class HarmonicSpread {
 public:
  // V  #V×3 positions, T  #T×3 triangles (a polygon mesh: pass mesh.triangulate()),
  // known  #K vertex indices (repeats allowed: their values are averaged). Factorises once.
  // Throws InputError naming "known" for an index out of range or an empty list.
  HarmonicSpread(const Positions& V, const Triangles& T, const std::vector<int>& known);
  ~HarmonicSpread();
  HarmonicSpread(HarmonicSpread&&) noexcept;
  HarmonicSpread& operator=(HarmonicSpread&&) noexcept;

  // values  #K×#N (a column per field, e.g. per frame), rows in `known`'s order  →  #V×#N.
  // Throws InputError when the row count is not #K.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& values) const;
  int num_vertices() const { return num_vertices_; }

 private:
  struct Solver;
  int num_vertices_ = 0;
  std::vector<int> known_;                    // #K as given
  std::vector<int> fixed_;                    // distinct known vertices, sorted
  std::vector<int> free_index_;               // #V: index among the free vertices, or −1
  Eigen::SparseMatrix<double> L_free_fixed_;  // #free × #fixed block of the Laplacian
  std::unique_ptr<Solver> solver_;            // of the #free × #free block (regularised)
};

}  // namespace fg
