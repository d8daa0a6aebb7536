// Uniform subdivision of a mesh and of a whole rig through OpenSubdiv Far.
//
// Subdivision is linear in the control points, so one refinement operator S (#V_fine×#V, sparse)
// built once from the topology refines the neutral and carries every shape's delta exactly:
// fine_delta_k = S · delta_k.
#pragma once

#include <Eigen/SparseCore>

#include "core/mesh.hpp"
#include "core/rig.hpp"

namespace fg {

enum class SubdivisionScheme {
  Automatic,     // Loop when every face is a triangle, Catmull-Clark otherwise
  CatmullClark,  // quads (and any polygons)
  Loop,          // triangles only
};

struct SubdivisionOptions {
  int levels = 1;  // 0 … 3
  SubdivisionScheme scheme = SubdivisionScheme::Automatic;
};

struct SubdivisionOperator {
  Eigen::SparseMatrix<double, Eigen::RowMajor> S;  // #V_fine×#V refinement weights
  std::vector<int> face_sizes;                     // topology of the finest level
  std::vector<int> face_vertices;
  SubdivisionScheme scheme = SubdivisionScheme::CatmullClark;  // the scheme actually used

  // Refined mesh of positions V (#V×3).
  Mesh refine(const Positions& V) const;
};

// Builds the operator from the topology of `mesh` (positions are not used). Throws InputError on
// levels outside 0…3, Loop on a mesh with non-triangular faces, or a topology OpenSubdiv rejects
// (non-manifold edges).
SubdivisionOperator make_subdivision_operator(const Mesh& mesh, const SubdivisionOptions& options);

// Subdivides the neutral and carries every delta (and names). Region labels are carried from the
// nearest coarse control vertex (the one with the largest stencil weight).
Rig subdivide_rig(const Rig& rig, const SubdivisionOptions& options);

}  // namespace fg
