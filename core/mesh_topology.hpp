// Vertex connectivity of polygon meshes: adjacency, rings around a vertex set, boundary loops.
#pragma once

#include <string>
#include <vector>

#include "core/mesh.hpp"

namespace fg {

// Compressed vertex adjacency over the polygon edges (quads are not split: a quad's diagonal is
// not an edge). Neighbours of vertex v are neighbours[offsets[v] .. offsets[v+1]), sorted and
// unique.
struct VertexAdjacency {
  std::vector<int> offsets;     // #V+1
  std::vector<int> neighbours;  // 2·#E

  int num_vertices() const { return static_cast<int>(offsets.size()) - 1; }
  int degree(int v) const { return offsets[v + 1] - offsets[v]; }
};

// Adjacency of `mesh`'s #V vertices through its polygon edges. Isolated vertices have degree 0.
VertexAdjacency vertex_adjacency(const Mesh& mesh);

// Vertices within `rings` edge hops of `seeds` but not in `seeds` (seeds need not be unique),
// sorted. rings = 0 gives an empty list. Throws InputError naming "seeds" on an index out of
// range, or "rings" if it is negative.
std::vector<int> vertex_rings(const VertexAdjacency& adjacency, const std::vector<int>& seeds,
                              int rings);

// Per-vertex hop distance from `seeds` (0 on the seeds), capped: vertices farther than
// `max_rings` (or unreachable) get -1. Same errors as vertex_rings.
std::vector<int> ring_distance(const VertexAdjacency& adjacency, const std::vector<int>& seeds,
                               int max_rings);

// The vertices of `region` (sorted unique indices) that have a neighbour outside it, sorted.
std::vector<int> region_border(const VertexAdjacency& adjacency, const std::vector<int>& region);

// Boundary loops of a polygon mesh: cycles of edges used by exactly one face, each loop as an
// ordered vertex list following the faces' orientation. Loops are sorted longest first. Throws
// InputError naming `context` if the boundary is not a set of simple cycles (non-manifold
// vertex: a vertex with more than one outgoing boundary edge).
std::vector<std::vector<int>> boundary_loops(const Mesh& mesh, const std::string& context = "mesh");

}  // namespace fg
