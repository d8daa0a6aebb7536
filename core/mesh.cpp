#include "core/mesh.hpp"

#include <cmath>

#include "core/error.hpp"

namespace fg {

std::vector<int> Mesh::face_offsets() const {
  std::vector<int> offsets(face_sizes.size() + 1, 0);
  for (size_t f = 0; f < face_sizes.size(); ++f) offsets[f + 1] = offsets[f] + face_sizes[f];
  return offsets;
}

Triangles Mesh::triangulate() const {
  Eigen::Index count = 0;
  for (int size : face_sizes) count += size - 2;
  Triangles T(count, 3);
  Eigen::Index t = 0;
  size_t corner = 0;
  for (int size : face_sizes) {
    for (int k = 1; k + 1 < size; ++k, ++t) {
      T(t, 0) = face_vertices[corner];
      T(t, 1) = face_vertices[corner + k];
      T(t, 2) = face_vertices[corner + k + 1];
    }
    corner += static_cast<size_t>(size);
  }
  return T;
}

void require_finite(const Positions& P, const std::string& context) {
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    if (!P.row(i).allFinite()) {
      throw InputError(context + ": vertex " + std::to_string(i) +
                       " has a NaN or infinite coordinate");
    }
  }
}

void Mesh::validate(const std::string& context) const {
  if (V.rows() == 0) throw InputError(context + ": the mesh has no vertices");
  if (face_sizes.empty()) throw InputError(context + ": the mesh has no faces");
  require_finite(V, context);
  size_t corner = 0;
  for (size_t f = 0; f < face_sizes.size(); ++f) {
    const int size = face_sizes[f];
    if (size < 3) {
      throw InputError(context + ": face " + std::to_string(f) + " has " + std::to_string(size) +
                       " corners (at least 3 needed)");
    }
    if (corner + static_cast<size_t>(size) > face_vertices.size()) {
      throw InputError(context + ": face " + std::to_string(f) +
                       " runs past the end of the corner list");
    }
    for (int k = 0; k < size; ++k) {
      const int v = face_vertices[corner + static_cast<size_t>(k)];
      if (v < 0 || v >= V.rows()) {
        throw InputError(context + ": face " + std::to_string(f) + " uses vertex index " +
                         std::to_string(v) + " out of range (the mesh has " +
                         std::to_string(V.rows()) + " vertices)");
      }
    }
    corner += static_cast<size_t>(size);
  }
  if (corner != face_vertices.size()) {
    throw InputError(context + ": " + std::to_string(face_vertices.size() - corner) +
                     " corner indices are not used by any face");
  }
}

Mesh with_positions(const Mesh& topology, const Positions& V) {
  Mesh mesh;
  mesh.V = V;
  mesh.face_sizes = topology.face_sizes;
  mesh.face_vertices = topology.face_vertices;
  return mesh;
}

bool same_topology(const Mesh& a, const Mesh& b) {
  return a.face_sizes == b.face_sizes && a.face_vertices == b.face_vertices;
}

}  // namespace fg
