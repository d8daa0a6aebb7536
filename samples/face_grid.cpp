#include "samples/face_grid.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace fg::samples {

double CanonicalEllipse::rho(double u, double v) const {
  const double a = (u - center_u) / radius_u, b = (v - center_v) / radius_v;
  return std::sqrt(a * a + b * b);
}

namespace {

double grid_coordinate(int index, int count) {
  return -1.0 + 2.0 * index / (count - 1);
}

// Cells are (i, j) with i < columns-1 along u and j < rows-1 along v; -1 marks a kept cell,
// otherwise the hole the cell belongs to.
std::vector<int> cut_cells(const FaceLayout& layout) {
  const int cu = layout.columns - 1, cv = layout.rows - 1;
  const auto holes = layout.holes();
  std::vector<int> hole_of_cell(static_cast<size_t>(cu * cv), -1);
  for (int j = 0; j < cv; ++j) {
    for (int i = 0; i < cu; ++i) {
      const double u =
          0.5 * (grid_coordinate(i, layout.columns) + grid_coordinate(i + 1, layout.columns));
      const double v =
          0.5 * (grid_coordinate(j, layout.rows) + grid_coordinate(j + 1, layout.rows));
      for (size_t h = 0; h < holes.size(); ++h)
        if (holes[h].rho(u, v) < 1.0) hole_of_cell[static_cast<size_t>(j * cu + i)] = int(h);
    }
  }
  // A vertex whose four cells alternate removed/kept around it would join two boundary loops at
  // one point (a non-manifold vertex): remove one of its kept cells too, until none is left.
  for (bool changed = true; changed;) {
    changed = false;
    for (int j = 1; j < cv; ++j) {
      for (int i = 1; i < cu; ++i) {
        int& a = hole_of_cell[static_cast<size_t>((j - 1) * cu + i - 1)];
        int& b = hole_of_cell[static_cast<size_t>((j - 1) * cu + i)];
        int& c = hole_of_cell[static_cast<size_t>(j * cu + i - 1)];
        int& d = hole_of_cell[static_cast<size_t>(j * cu + i)];
        if (a >= 0 && d >= 0 && b < 0 && c < 0) {
          b = a;
          changed = true;
        } else if (b >= 0 && c >= 0 && a < 0 && d < 0) {
          a = b;
          changed = true;
        }
      }
    }
  }
  return hole_of_cell;
}

// Every corner of the quad turns left (a convex, unfolded quad in the canonical plane), by a
// margin relative to the cell size.
bool quad_is_convex(const Eigen::MatrixX2d& uv, const int* corners, double min_cross) {
  for (int k = 0; k < 4; ++k) {
    const Eigen::RowVector2d a = uv.row(corners[k]), b = uv.row(corners[(k + 1) % 4]),
                             c = uv.row(corners[(k + 3) % 4]);
    const Eigen::RowVector2d e1 = b - a, e2 = c - a;
    if (e1.x() * e2.y() - e1.y() * e2.x() < min_cross) return false;
  }
  return true;
}

// Moves each rim vertex onto its ellipse (radially, in the ellipse's normalised frame) so the
// openings are smooth rather than staircased — or only part way where the full move would fold
// or squash one of its quads (near the narrow tips of the mouth).
void snap_rims_to_ellipses(const FaceLayout& layout, FaceGrid& grid,
                           const std::vector<std::vector<int>>& faces_of_vertex) {
  const auto holes = layout.holes();
  const double cell_area = (2.0 / (layout.columns - 1)) * (2.0 / (layout.rows - 1));
  for (Eigen::Index m = 0; m < grid.uv.rows(); ++m) {
    const int hole = grid.rim_hole[static_cast<size_t>(m)];
    if (hole < 0) continue;
    const CanonicalEllipse& e = holes[static_cast<size_t>(hole)];
    const Eigen::RowVector2d start = grid.uv.row(m);
    const double rho = e.rho(start.x(), start.y());
    if (rho < 1e-9) continue;
    const Eigen::RowVector2d center(e.center_u, e.center_v);
    const Eigen::RowVector2d target = center + (start - center) / rho;
    for (double t : {1.0, 0.75, 0.5, 0.25}) {
      grid.uv.row(m) = start + t * (target - start);
      bool ok = true;
      for (int face : faces_of_vertex[static_cast<size_t>(m)])
        ok = ok && quad_is_convex(grid.uv, &grid.topology.face_vertices[size_t(4 * face)],
                                  0.15 * cell_area);
      if (ok) break;
      grid.uv.row(m) = start;  // the grid position is always valid
    }
  }
}

}  // namespace

FaceGrid make_face_grid(const FaceLayout& layout) {
  if (layout.columns < 8 || layout.rows < 8) {
    throw InputError("make_face_grid: the grid needs at least 8×8 vertices (got " +
                     std::to_string(layout.columns) + "×" + std::to_string(layout.rows) + ")");
  }
  const int cu = layout.columns - 1, cv = layout.rows - 1;
  const std::vector<int> hole_of_cell = cut_cells(layout);

  // Grid vertex (i, j) → mesh vertex, for the vertices some kept cell uses; also the hole whose
  // removed cell touches it.
  const size_t grid_vertices = static_cast<size_t>(layout.columns * layout.rows);
  std::vector<int> used(grid_vertices, 0), rim(grid_vertices, -1);
  auto grid_id = [&](int i, int j) { return static_cast<size_t>(j * layout.columns + i); };
  for (int j = 0; j < cv; ++j) {
    for (int i = 0; i < cu; ++i) {
      const int hole = hole_of_cell[static_cast<size_t>(j * cu + i)];
      for (int corner = 0; corner < 4; ++corner) {
        const size_t g = grid_id(i + (corner & 1), j + (corner >> 1));
        if (hole < 0)
          used[g] = 1;
        else
          rim[g] = hole;
      }
    }
  }
  std::vector<int> mesh_id(grid_vertices, -1);
  int count = 0;
  for (size_t g = 0; g < grid_vertices; ++g)
    if (used[g]) mesh_id[g] = count++;

  FaceGrid grid;
  grid.uv.resize(count, 2);
  grid.rim_hole.assign(static_cast<size_t>(count), -1);
  for (int j = 0; j < layout.rows; ++j) {
    for (int i = 0; i < layout.columns; ++i) {
      const int m = mesh_id[grid_id(i, j)];
      if (m < 0) continue;
      grid.uv(m, 0) = grid_coordinate(i, layout.columns);
      grid.uv(m, 1) = grid_coordinate(j, layout.rows);
      grid.rim_hole[static_cast<size_t>(m)] = rim[grid_id(i, j)];
    }
  }
  std::vector<std::vector<int>> faces_of_vertex(static_cast<size_t>(count));
  for (int j = 0; j < cv; ++j) {
    for (int i = 0; i < cu; ++i) {
      if (hole_of_cell[static_cast<size_t>(j * cu + i)] >= 0) continue;
      const int face = grid.topology.num_faces();
      grid.topology.face_sizes.push_back(4);
      for (const auto& [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        const int m = mesh_id[grid_id(i + di, j + dj)];
        grid.topology.face_vertices.push_back(m);
        faces_of_vertex[static_cast<size_t>(m)].push_back(face);
      }
    }
  }
  snap_rims_to_ellipses(layout, grid, faces_of_vertex);
  grid.topology.V = Positions::Zero(count, 3);
  grid.topology.V.leftCols(2) = grid.uv;
  return grid;
}

}  // namespace fg::samples
