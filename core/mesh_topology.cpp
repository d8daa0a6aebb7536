#include "core/mesh_topology.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace fg {

VertexAdjacency vertex_adjacency(const Mesh& mesh) {
  const int n = mesh.num_vertices();
  const std::vector<int> offsets = mesh.face_offsets();
  std::vector<std::pair<int, int>> edges;
  edges.reserve(2 * mesh.face_vertices.size());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int begin = offsets[f], size = offsets[f + 1] - begin;
    for (int c = 0; c < size; ++c) {
      const int a = mesh.face_vertices[begin + c];
      const int b = mesh.face_vertices[begin + (c + 1) % size];
      if (a == b) continue;
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  VertexAdjacency adjacency;
  adjacency.offsets.assign(n + 1, 0);
  for (const auto& [a, b] : edges) ++adjacency.offsets[a + 1];
  for (int v = 0; v < n; ++v) adjacency.offsets[v + 1] += adjacency.offsets[v];
  adjacency.neighbours.reserve(edges.size());
  for (const auto& edge : edges) adjacency.neighbours.push_back(edge.second);
  return adjacency;
}

std::vector<int> ring_distance(const VertexAdjacency& adjacency, const std::vector<int>& seeds,
                               int max_rings) {
  if (max_rings < 0) throw InputError("rings: must be ≥ 0, got " + std::to_string(max_rings));
  const int n = adjacency.num_vertices();
  std::vector<int> distance(n, -1);
  std::vector<int> front;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const int s = seeds[i];
    if (s < 0 || s >= n)
      throw InputError("seeds[" + std::to_string(i) + "]: vertex " + std::to_string(s) +
                       " out of range (the mesh has " + std::to_string(n) + " vertices)");
    if (distance[s] != 0) front.push_back(s);
    distance[s] = 0;
  }
  for (int ring = 1; ring <= max_rings && !front.empty(); ++ring) {
    std::vector<int> next;
    for (const int v : front)
      for (int k = adjacency.offsets[v]; k < adjacency.offsets[v + 1]; ++k) {
        const int w = adjacency.neighbours[k];
        if (distance[w] < 0) {
          distance[w] = ring;
          next.push_back(w);
        }
      }
    front = std::move(next);
  }
  return distance;
}

std::vector<int> vertex_rings(const VertexAdjacency& adjacency, const std::vector<int>& seeds,
                              int rings) {
  const std::vector<int> distance = ring_distance(adjacency, seeds, rings);
  std::vector<int> result;
  for (int v = 0; v < static_cast<int>(distance.size()); ++v)
    if (distance[v] > 0) result.push_back(v);
  return result;
}

std::vector<int> region_border(const VertexAdjacency& adjacency, const std::vector<int>& region) {
  const int n = adjacency.num_vertices();
  std::vector<char> inside(n, 0);
  for (std::size_t i = 0; i < region.size(); ++i) {
    if (region[i] < 0 || region[i] >= n)
      throw InputError("region[" + std::to_string(i) + "]: vertex " + std::to_string(region[i]) +
                       " out of range (the mesh has " + std::to_string(n) + " vertices)");
    inside[region[i]] = 1;
  }
  std::vector<int> border;
  for (int v = 0; v < n; ++v) {
    if (!inside[v]) continue;
    for (int k = adjacency.offsets[v]; k < adjacency.offsets[v + 1]; ++k)
      if (!inside[adjacency.neighbours[k]]) {
        border.push_back(v);
        break;
      }
  }
  return border;
}

std::vector<std::vector<int>> boundary_loops(const Mesh& mesh, const std::string& context) {
  // A directed edge a→b is on the boundary when no face uses it in either direction other than
  // this one; with consistently oriented faces the interior edges appear once each way.
  std::map<std::pair<int, int>, int> edge_uses;
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int begin = offsets[f], size = offsets[f + 1] - begin;
    for (int c = 0; c < size; ++c) {
      const int a = mesh.face_vertices[begin + c];
      const int b = mesh.face_vertices[begin + (c + 1) % size];
      ++edge_uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::map<int, int> next;  // boundary: vertex → following vertex along the loop
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int begin = offsets[f], size = offsets[f + 1] - begin;
    for (int c = 0; c < size; ++c) {
      const int a = mesh.face_vertices[begin + c];
      const int b = mesh.face_vertices[begin + (c + 1) % size];
      if (edge_uses[{std::min(a, b), std::max(a, b)}] != 1) continue;
      if (!next.emplace(a, b).second)
        throw InputError(context + ": vertex " + std::to_string(a) +
                         " has several boundary edges leaving it (non-manifold boundary)");
    }
  }
  std::vector<std::vector<int>> loops;
  while (!next.empty()) {
    std::vector<int> loop;
    int v = next.begin()->first;
    const int start = v;
    do {
      const auto it = next.find(v);
      if (it == next.end())
        throw InputError(context + ": the boundary through vertex " + std::to_string(start) +
                         " is not a closed loop");
      loop.push_back(v);
      v = it->second;
      next.erase(it);
    } while (v != start);
    loops.push_back(std::move(loop));
  }
  std::stable_sort(loops.begin(), loops.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return loops;
}

}  // namespace fg
