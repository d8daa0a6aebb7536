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

// Exactly antisymmetric: the mirror index count-1-index gives the negated value, bit for bit, so
// the left and right halves of every face are mirror images.
double grid_coordinate(int index, int count) {
  return double(2 * index - (count - 1)) / double(count - 1);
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
// or squash one of its quads (near the narrow tips of the mouth). The moves are reduced for all
// offending vertices at once, never in a sweep order, so the grid stays mirror-symmetric.
void snap_rims_to_ellipses(const FaceLayout& layout, FaceGrid& grid) {
  const auto holes = layout.holes();
  const double min_cross = 0.15 * (2.0 / (layout.columns - 1)) * (2.0 / (layout.rows - 1));
  const Eigen::MatrixX2d start = grid.uv;
  Eigen::MatrixX2d target = start;
  std::vector<double> share(static_cast<size_t>(start.rows()), 0.0);
  for (Eigen::Index m = 0; m < start.rows(); ++m) {
    const int hole = grid.rim_hole[static_cast<size_t>(m)];
    if (hole < 0) continue;
    const CanonicalEllipse& e = holes[static_cast<size_t>(hole)];
    const double rho = e.rho(start(m, 0), start(m, 1));
    if (rho < 1e-9) continue;
    const Eigen::RowVector2d center(e.center_u, e.center_v);
    target.row(m) = center + (start.row(m) - center) / rho;
    share[static_cast<size_t>(m)] = 1.0;
  }
  const std::vector<int>& corners = grid.topology.face_vertices;
  for (int round = 0; round < 5; ++round) {
    for (Eigen::Index m = 0; m < start.rows(); ++m)
      grid.uv.row(m) = start.row(m) + share[size_t(m)] * (target.row(m) - start.row(m));
    std::vector<int> shrink;
    for (int f = 0; f < grid.topology.num_faces(); ++f) {
      if (quad_is_convex(grid.uv, &corners[size_t(4 * f)], min_cross)) continue;
      for (int k = 0; k < 4; ++k) shrink.push_back(corners[size_t(4 * f + k)]);
    }
    if (shrink.empty()) break;
    for (int m : shrink) share[size_t(m)] = std::max(0.0, share[size_t(m)] - 0.25);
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
  for (int j = 0; j < cv; ++j) {
    for (int i = 0; i < cu; ++i) {
      if (hole_of_cell[static_cast<size_t>(j * cu + i)] >= 0) continue;
      grid.topology.face_sizes.push_back(4);
      for (const auto& [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}})
        grid.topology.face_vertices.push_back(mesh_id[grid_id(i + di, j + dj)]);
    }
  }
  snap_rims_to_ellipses(layout, grid);
  grid.topology.V = Positions::Zero(count, 3);
  grid.topology.V.leftCols(2) = grid.uv;
  return grid;
}

}  // namespace fg::samples
