// Test and benchmark support: a procedural planar grid (no data files needed).
#pragma once

#include "core/mesh.hpp"

namespace fg::testing {

// (cells_x+1)·(cells_y+1) vertices on the z = 0 plane, `spacing` apart, centred on the origin;
// vertex (i, j) is row j·(cells_x+1) + i. Quads (counter-clockwise), or each quad split along
// its (i,j)–(i+1,j+1) diagonal when quads = false.
inline Mesh grid_mesh(int cells_x, int cells_y, double spacing = 1.0, bool quads = true) {
  Mesh mesh;
  const int nx = cells_x + 1, ny = cells_y + 1;
  mesh.V.resize(nx * ny, 3);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      mesh.V.row(j * nx + i) << (i - 0.5 * cells_x) * spacing, (j - 0.5 * cells_y) * spacing, 0.0;
  for (int j = 0; j < cells_y; ++j)
    for (int i = 0; i < cells_x; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      if (quads) {
        mesh.face_sizes.push_back(4);
        mesh.face_vertices.insert(mesh.face_vertices.end(), {a, b, c, d});
      } else {
        mesh.face_sizes.insert(mesh.face_sizes.end(), {3, 3});
        mesh.face_vertices.insert(mesh.face_vertices.end(), {a, b, c, a, c, d});
      }
    }
  return mesh;
}

}  // namespace fg::testing
