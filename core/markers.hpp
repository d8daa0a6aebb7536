// Feature-point correspondences between the source and the target (the paper's markers).
#pragma once

#include <string>
#include <vector>

namespace fg {

struct Marker {
  std::string name;           // e.g. "lip_corner_L"
  int source_vertex = -1;     // vertex of the source mesh, or -1 for mocap (see source_marker)
  std::string source_marker;  // mocap: the column name in markers.csv / .trc; empty otherwise
  int target_vertex = -1;     // vertex of the target mesh
  std::string region;         // "upper", "lower", or any region name
};

struct MarkerSet {
  std::vector<Marker> markers;

  int size() const { return static_cast<int>(markers.size()); }
  // Distinct region names in order of first appearance.
  std::vector<std::string> region_names() const;
  // Indices (into `markers`) of the markers of region `region`.
  std::vector<int> indices_in_region(const std::string& region) const;
  std::vector<int> source_vertices() const;
  std::vector<int> target_vertices() const;

  // Throws InputError naming `context` on duplicate names, duplicate target vertices, vertex
  // indices out of range (a count < 0 skips that side), a marker with neither a source vertex nor
  // a source marker name, or an empty region.
  void validate(const std::string& context, int source_vertex_count,
                int target_vertex_count) const;
};

}  // namespace fg
