// Regions (Kim et al. 2011 §3): which markers, target vertices and shapes belong to which region
// of the face. The retarget pipeline (core/retarget_stages.hpp) solves and sculpts per region.
#pragma once

#include <string>
#include <vector>

#include "core/markers.hpp"
#include "core/mesh.hpp"
#include "core/rig.hpp"

namespace fg {

// The markers of each region, in the MarkerSet's order.
struct MarkerRegions {
  std::vector<std::string> names;         // #R region names, in order of first appearance
  std::vector<std::vector<int>> markers;  // #R lists of marker indices
  std::vector<int> marker_region;         // #M region index of each marker

  int size() const { return static_cast<int>(names.size()); }
  // Marker-matrix rows (3 per marker) of region r, ascending.
  std::vector<int> rows(int r) const;
};

MarkerRegions marker_regions(const MarkerSet& markers);

// Per-vertex regions of the target, named as the markers' regions. Uses `rig.regions` when it is
// present (every marker region must exist there, else InputError naming the region); otherwise
// each vertex takes the region of its nearest target marker (Euclidean, on the neutral).
Regions target_vertex_regions(const Rig& rig, const MarkerSet& markers,
                              const MarkerRegions& regions);

// Regions a shape belongs to. A shape's energy in region r is Σ‖delta_k‖² over r's markers; it
// belongs to the region holding most energy and to every other region holding at least
// `shared_fraction` × that maximum (so 1 keeps each shape in one region, 0 puts every moving shape
// everywhere). A shape that does not move any marker belongs to no region (its weight stays 0).
// marker_vertices  #M vertex of each marker on `rig`.  Returns #K sorted region lists.
// The same for one shape's delta (#V×3).
std::vector<int> shape_regions_of(const Positions& delta, const std::vector<int>& marker_vertices,
                                  const MarkerRegions& regions, double shared_fraction);
std::vector<std::vector<int>> assign_shapes_to_regions(const Rig& rig,
                                                       const std::vector<int>& marker_vertices,
                                                       const MarkerRegions& regions,
                                                       double shared_fraction);

}  // namespace fg
