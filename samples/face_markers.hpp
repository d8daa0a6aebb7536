// Feature points and regions of the sample faces, placed on the canonical face: the paper's
// 24 upper-face and 30 lower-face markers (brows, lids, forehead, nose bridge / lips, mouth
// corners, cheeks, nose, chin, jaw), and the upper/lower split of the vertices.
#pragma once

#include <string>
#include <vector>

#include "core/markers.hpp"
#include "core/rig.hpp"
#include "samples/face_grid.hpp"
#include "samples/face_layout.hpp"

namespace fg::samples {

struct CanonicalMarker {
  std::string name;  // e.g. "lip_corner_L"
  double u = 0.0, v = 0.0;
  std::string region;  // "upper" or "lower"
};

// 24 "upper" then 30 "lower" markers, left/right pairs mirrored (_L at +u).
std::vector<CanonicalMarker> sample_marker_layout(const FaceLayout& layout);

// Each marker on the grid vertex nearest to its canonical place. Source and target share the
// grid, so source_vertex == target_vertex. Throws SolveError if two markers land on one vertex
// (the grid is too coarse for the layout).
MarkerSet place_sample_markers(const FaceLayout& layout, const FaceGrid& grid);

// {"upper", "lower"}: a vertex is upper when its canonical v is above layout.region_split_v.
Regions sample_regions(const FaceLayout& layout, const FaceGrid& grid);

}  // namespace fg::samples
