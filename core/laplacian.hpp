// Cotangent Laplacian (positive semidefinite convention) and lumped (barycentric) mass.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/mesh.hpp"

namespace fg {

struct CotangentOptions {
  // Each cotangent is clamped to [-max_cotangent, max_cotangent]: a needle triangle (angle near 0
  // or π) would otherwise give an unbounded weight. 1e3 ≈ an angle of 0.057°; ordinary meshes
  // never reach it, so the operator is the exact cotangent matrix there.
  double max_cotangent = 1e3;
  // Triangles whose area is at most degenerate_area_ratio × (longest edge)² contribute nothing
  // (zero-area / collapsed triangles have no defined angles). Obtuse triangles are kept with their
  // negative cotangent: L stays positive semidefinite (it is the P1 finite-element stiffness
  // matrix), only the M-matrix property is lost.
  double degenerate_area_ratio = 1e-12;
};

// L  #V×#V symmetric, L_ij = −½ Σ cot(angles opposite edge ij) for i≠j, L_ii = −Σ_j L_ij,
// so xᵀLx = ½ Σ_edges w_ij (x_i − x_j)² ≥ 0 for positive weights and L·1 = 0 always.
// V  #V×3 positions, T  #T×3 triangle indices (a polygon mesh: pass mesh.triangulate()).
// Throws InputError naming "T" on an index out of range.
Eigen::SparseMatrix<double> cotangent_laplacian(const Positions& V, const Triangles& T,
                                                const CotangentOptions& options = {});

// m  #V: each vertex gets a third of the area of every triangle incident to it (the barycentric
// lumped mass); isolated vertices and vertices of degenerate triangles only get 0.
// V  #V×3, T  #T×3.
Eigen::VectorXd lumped_mass(const Positions& V, const Triangles& T);

// Mean length of the distinct edges of T (for scale normalisation); 0 when T is empty.
double mean_edge_length(const Positions& V, const Triangles& T);

}  // namespace fg
