#include "core/markers.hpp"

#include <algorithm>
#include <set>

#include "core/error.hpp"

namespace fg {

std::vector<std::string> MarkerSet::region_names() const {
  std::vector<std::string> names;
  for (const Marker& m : markers)
    if (std::find(names.begin(), names.end(), m.region) == names.end()) names.push_back(m.region);
  return names;
}

std::vector<int> MarkerSet::indices_in_region(const std::string& region) const {
  std::vector<int> out;
  for (size_t i = 0; i < markers.size(); ++i)
    if (markers[i].region == region) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> MarkerSet::source_vertices() const {
  std::vector<int> out;
  out.reserve(markers.size());
  for (const Marker& m : markers) out.push_back(m.source_vertex);
  return out;
}

std::vector<int> MarkerSet::target_vertices() const {
  std::vector<int> out;
  out.reserve(markers.size());
  for (const Marker& m : markers) out.push_back(m.target_vertex);
  return out;
}

void MarkerSet::validate(const std::string& context, int source_vertex_count,
                         int target_vertex_count) const {
  if (markers.empty()) throw InputError(context + ": no markers");
  std::set<std::string> names;
  std::set<int> targets;
  for (size_t i = 0; i < markers.size(); ++i) {
    const Marker& m = markers[i];
    const std::string where = context + ": marker " + std::to_string(i) +
                              (m.name.empty() ? std::string() : " '" + m.name + "'");
    if (m.name.empty()) throw InputError(where + " has no name");
    if (!names.insert(m.name).second) throw InputError(where + " appears twice");
    if (m.region.empty()) throw InputError(where + " has no region");
    if (m.source_vertex < 0 && m.source_marker.empty())
      throw InputError(where + " has neither a source_vertex nor a source_marker");
    if (source_vertex_count >= 0 && m.source_vertex >= source_vertex_count) {
      throw InputError(where + ": source_vertex " + std::to_string(m.source_vertex) +
                       " out of range (the source has " + std::to_string(source_vertex_count) +
                       " vertices)");
    }
    if (m.target_vertex < 0 ||
        (target_vertex_count >= 0 && m.target_vertex >= target_vertex_count)) {
      throw InputError(where + ": target_vertex " + std::to_string(m.target_vertex) +
                       " out of range (the target has " + std::to_string(target_vertex_count) +
                       " vertices)");
    }
    if (!targets.insert(m.target_vertex).second) {
      throw InputError(where + ": target_vertex " + std::to_string(m.target_vertex) +
                       " is already used by another marker");
    }
  }
}

}  // namespace fg
