// What the viewport uploads for one pane: a triangle soup built from a polygon mesh (three
// unshared corners per triangle, so each corner carries its own wireframe coordinates), with
// smooth vertex normals and a per-vertex region tint. Qt- and GL-free, so it is unit-tested.
#pragma once

#include <array>
#include <vector>

#include "core/mesh.hpp"

namespace fg::ui {

// One triangle corner, interleaved as the vertex shader reads it.
struct RenderVertex {
  std::array<float, 3> position;
  std::array<float, 3> normal;  // area-weighted smooth vertex normal (unit)
  // Distance-to-edge coordinates: corner i has 1 at i and 0 elsewhere; an edge that is only the
  // fan diagonal of a polygon gets +1 on the component opposite it, so the wireframe skips it.
  std::array<float, 3> edge;
  float region;  // index into the region palette, −1 for none
  float heat;    // heat-map value in [0, 1], −1 for none
};

struct RenderGeometry {
  std::vector<RenderVertex> corners;                                           // 3 per triangle
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // bounds of V
};

// #V×3 area-weighted vertex normals of the polygon mesh `topology` at positions V (#V×3); zero
// rows for isolated vertices.
Positions vertex_normals(const Mesh& topology, const Positions& V);

// Triangle soup of `topology` at positions V (#V×3). `vertex_region` is empty or #V region
// indices (−1: none); `vertex_heat` empty or #V heat-map values in [0, 1] (clamped).
RenderGeometry build_render_geometry(const Mesh& topology, const Positions& V,
                                     const std::vector<int>& vertex_region,
                                     const Eigen::VectorXf& vertex_heat = {});

// Bounds (lo, hi) of the rows of P (#N×3); zeros when P is empty.
std::array<Eigen::Vector3d, 2> bounds_of(const Positions& P);

}  // namespace fg::ui
