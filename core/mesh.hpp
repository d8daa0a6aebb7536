// Polygon mesh: positions plus faces of any size (quads kept), a triangulated view on demand.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fg {

// Row-major #V×3 positions: one vertex per row, contiguous xyz (matches glTF/OBJ buffers).
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// #T×3 triangle vertex indices.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Mesh {
  Positions V;                     // #V×3 vertex positions
  std::vector<int> face_sizes;     // #F: number of corners of each face (3, 4, ...)
  std::vector<int> face_vertices;  // Σ face_sizes: corner vertex indices, face after face

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(face_sizes.size()); }

  // #F+1 offsets into face_vertices (face f spans [offsets[f], offsets[f+1])).
  std::vector<int> face_offsets() const;

  // Fan triangulation of every face, in face order: #T×3 with #T = Σ (size − 2).
  Triangles triangulate() const;

  // Throws InputError naming `context` (usually the file) if the mesh is empty, a face has fewer
  // than 3 corners or an index is out of range, a face size disagrees with face_vertices, or a
  // coordinate is NaN/inf.
  void validate(const std::string& context) const;
};

// A mesh with the same connectivity as `topology` and positions `V` (#V×3).
Mesh with_positions(const Mesh& topology, const Positions& V);

// True if both meshes have identical face lists (same sizes and corner indices).
bool same_topology(const Mesh& a, const Mesh& b);

// Throws InputError naming `context` if any coordinate of P is NaN or infinite; the message gives
// the first offending row.
void require_finite(const Positions& P, const std::string& context);

}  // namespace fg
