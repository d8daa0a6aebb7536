// The JSON files of a retargeting case (docs/design.md, "Files of a retargeting case"):
//   markers.json  {"markers": [{"name": "lip_corner_L", "source_vertex": 812,
//                               "target_vertex": 640, "region": "lower"}, ...]}
//                 (mocap: "source_marker": "LMouth" instead of "source_vertex")
//   regions.json  {"regions": ["upper", "lower"], "target_vertex_region": [0, 0, 1, ...]}
#pragma once

#include <filesystem>

#include "core/markers.hpp"
#include "core/rig.hpp"

namespace fg {

// Throws InputError naming the file (and the marker index / JSON line) on malformed JSON, missing
// or mistyped fields, duplicated names or target vertices.
MarkerSet read_markers_json(const std::filesystem::path& path);
void write_markers_json(const std::filesystem::path& path, const MarkerSet& markers);

// Throws InputError naming the file on malformed JSON or labels out of range.
Regions read_regions_json(const std::filesystem::path& path);
void write_regions_json(const std::filesystem::path& path, const Regions& regions);

}  // namespace fg
