// The canonical quad grid of the sample faces: a structured grid over the (u, v) domain of
// FaceLayout with the eye and mouth openings cut out.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mesh.hpp"
#include "samples/face_layout.hpp"

namespace fg::samples {

struct FaceGrid {
  Mesh topology;              // all quads, CCW seen from the front (+z); V = (u, v, 0)
  Eigen::MatrixX2d uv;        // #V×2 canonical coordinates of each vertex
  std::vector<int> rim_hole;  // #V: index into FaceLayout::holes() of the opening whose rim
                              // the vertex lies on, or -1
};

// Removes every grid cell whose centre lies inside an opening (plus, where a cut would leave two
// holes touching at a single corner, one cell more, so the mesh stays manifold), drops the
// vertices no quad uses, and moves each rim vertex onto its ellipse (part way where the full move
// would fold a quad) so the openings are smooth rather than staircased. Throws InputError if the
// grid is smaller than 8×8.
FaceGrid make_face_grid(const FaceLayout& layout);

}  // namespace fg::samples
