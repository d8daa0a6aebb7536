#include "core/region_assignment.hpp"

#include <algorithm>
#include <limits>

#include "core/error.hpp"

namespace fg {

std::vector<int> MarkerRegions::rows(int r) const {
  std::vector<int> out;
  for (int m : markers[static_cast<size_t>(r)])
    for (int a = 0; a < 3; ++a) out.push_back(3 * m + a);
  return out;
}

MarkerRegions marker_regions(const MarkerSet& markers) {
  MarkerRegions out;
  out.names = markers.region_names();
  out.marker_region.assign(static_cast<size_t>(markers.size()), -1);
  for (size_t r = 0; r < out.names.size(); ++r) {
    out.markers.push_back(markers.indices_in_region(out.names[r]));
    for (int m : out.markers.back())
      out.marker_region[static_cast<size_t>(m)] = static_cast<int>(r);
  }
  return out;
}

Regions target_vertex_regions(const Rig& rig, const MarkerSet& markers,
                              const MarkerRegions& regions) {
  Regions out;
  out.names = regions.names;
  const int V = rig.num_vertices();
  out.vertex_region.assign(static_cast<size_t>(V), -1);
  if (!rig.regions.empty()) {
    std::vector<int> to_ours(rig.regions.names.size(), -1);
    for (size_t r = 0; r < regions.names.size(); ++r) {
      const int theirs = rig.regions.find(regions.names[r]);
      if (theirs < 0) {
        throw InputError("regions: the markers use region '" + regions.names[r] +
                         "' but the target's regions do not name it");
      }
      to_ours[static_cast<size_t>(theirs)] = static_cast<int>(r);
    }
    for (int v = 0; v < V; ++v)
      out.vertex_region[static_cast<size_t>(v)] =
          to_ours[static_cast<size_t>(rig.regions.vertex_region[static_cast<size_t>(v)])];
    return out;  // vertices of regions without markers stay -1: no region moves them
  }
  const Positions& N = rig.neutral.V;
  for (int v = 0; v < V; ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (int m = 0; m < markers.size(); ++m) {
      const double d2 =
          (N.row(v) - N.row(markers.markers[static_cast<size_t>(m)].target_vertex)).squaredNorm();
      if (d2 < best) {
        best = d2;
        out.vertex_region[static_cast<size_t>(v)] = regions.marker_region[static_cast<size_t>(m)];
      }
    }
  }
  return out;
}

std::vector<int> shape_regions_of(const Positions& delta, const std::vector<int>& marker_vertices,
                                  const MarkerRegions& regions, double shared_fraction) {
  if (!(shared_fraction >= 0 && shared_fraction <= 1))
    throw InputError("shared_region_fraction must lie in [0, 1]");
  std::vector<double> energy(static_cast<size_t>(regions.size()), 0.0);
  for (size_t m = 0; m < marker_vertices.size(); ++m)
    energy[static_cast<size_t>(regions.marker_region[m])] +=
        delta.row(marker_vertices[m]).squaredNorm();
  std::vector<int> out;
  const double most = energy.empty() ? 0.0 : *std::max_element(energy.begin(), energy.end());
  if (!(most > 0)) return out;
  for (int r = 0; r < regions.size(); ++r)
    if (energy[static_cast<size_t>(r)] >= shared_fraction * most ||
        energy[static_cast<size_t>(r)] == most)
      out.push_back(r);
  return out;
}

std::vector<std::vector<int>> assign_shapes_to_regions(const Rig& rig,
                                                       const std::vector<int>& marker_vertices,
                                                       const MarkerRegions& regions,
                                                       double shared_fraction) {
  std::vector<std::vector<int>> out;
  for (const Positions& delta : rig.deltas)
    out.push_back(shape_regions_of(delta, marker_vertices, regions, shared_fraction));
  return out;
}

}  // namespace fg
