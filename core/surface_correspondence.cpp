#include "core/surface_correspondence.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.hpp"

namespace fg {
namespace {

using Vec3 = Eigen::Vector3d;

// Closest point of p on triangle (a, b, c) as barycentric coordinates (Ericson, Real-Time Collision
// Detection, 5.1.5): region tests avoid any division by a degenerate triangle's area.
Vec3 closest_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) return {1, 0, 0};  // degenerate (zero-area) triangle: its first corner
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

// Triangles bucketed in a uniform grid of cubic cells over the surface's bounding box.
}  // namespace

class TriangleGrid {
 public:
  TriangleGrid(const Positions& V, const Triangles& T) : V_(V), T_(T) {
    lo_ = V.colwise().minCoeff().transpose();
    const Vec3 hi = V.colwise().maxCoeff().transpose();
    const Vec3 extent = (hi - lo_).cwiseMax(1e-12);
    // About two triangles per cell on a surface: cells ~ #T / 2 spread over a 2D sheet.
    const double area_like = extent[0] * extent[1] + extent[1] * extent[2] + extent[0] * extent[2];
    cell_ = std::sqrt(area_like / std::max<double>(1.0, 0.5 * static_cast<double>(T.rows())));
    cell_ = std::max(cell_, extent.maxCoeff() / 256.0);
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(extent[a] / cell_) + 1);
    cells_.resize(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2]);
    for (int t = 0; t < T.rows(); ++t) {
      Vec3 tlo = V.row(T(t, 0)).transpose(), thi = tlo;
      for (int k = 1; k < 3; ++k) {
        tlo = tlo.cwiseMin(V.row(T(t, k)).transpose());
        thi = thi.cwiseMax(V.row(T(t, k)).transpose());
      }
      const auto c0 = cell_of(tlo), c1 = cell_of(thi);
      for (int i = c0[0]; i <= c1[0]; ++i)
        for (int j = c0[1]; j <= c1[1]; ++j)
          for (int k = c0[2]; k <= c1[2]; ++k) cells_[index(i, j, k)].push_back(t);
    }
  }

  // Closest triangle and barycentric coordinates of p; searches shells of cells outwards until no
  // unsearched cell can hold a closer point.
  void query(const Vec3& p, int& best_t, Vec3& best_bary, double& best_d2) const {
    best_t = -1;
    best_d2 = std::numeric_limits<double>::infinity();
    const auto c = cell_of(p);
    auto visit = [&](int i, int j, int k) {
      for (int t : cells_[index(i, j, k)]) test(p, t, best_t, best_bary, best_d2);
    };
    for (int ring = 0;; ++ring) {
      // Only the shell's cells inside the grid: O(ring²) of them, not the (2·ring + 1)³ cube.
      const int i0 = std::max(0, c[0] - ring), i1 = std::min(dims_[0] - 1, c[0] + ring);
      const int j0 = std::max(0, c[1] - ring), j1 = std::min(dims_[1] - 1, c[1] + ring);
      const int k0 = std::max(0, c[2] - ring), k1 = std::min(dims_[2] - 1, c[2] + ring);
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j) {
          if (std::abs(i - c[0]) == ring || std::abs(j - c[1]) == ring) {
            for (int k = k0; k <= k1; ++k) visit(i, j, k);
          } else {
            if (c[2] - ring >= 0) visit(i, j, c[2] - ring);
            if (ring > 0 && c[2] + ring < dims_[2]) visit(i, j, c[2] + ring);
          }
        }
      const double unsearched = unsearched_distance(p, c, ring);
      if (unsearched == std::numeric_limits<double>::infinity()) break;  // every cell searched
      if (best_t >= 0 && best_d2 <= unsearched * unsearched) break;
    }
  }

  auto triangle(int t) const { return T_.row(t); }

 private:
  // The distance from p to the nearest cell outside the box of cells within `ring` of c (the
  // part searched so far); +inf when that box is the whole grid. Exact for points outside the
  // grid too, which a reflection or a far query can be.
  double unsearched_distance(const Vec3& p, const std::array<int, 3>& c, int ring) const {
    double d = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (c[a] - ring > 0) d = std::min(d, p[a] - (lo_[a] + (c[a] - ring) * cell_));
      if (c[a] + ring < dims_[a] - 1) d = std::min(d, lo_[a] + (c[a] + ring + 1) * cell_ - p[a]);
    }
    return std::max(d, 0.0);
  }
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::floor((p[a] - lo_[a]) / cell_)), 0, dims_[a] - 1);
    return c;
  }
  size_t index(int i, int j, int k) const {
    return (static_cast<size_t>(i) * dims_[1] + j) * dims_[2] + k;
  }
  void test(const Vec3& p, int t, int& best_t, Vec3& best_bary, double& best_d2) const {
    const Vec3 a = V_.row(T_(t, 0)), b = V_.row(T_(t, 1)), c = V_.row(T_(t, 2));
    const Vec3 bary = closest_barycentric(p, a, b, c);
    const double d2 = (bary[0] * a + bary[1] * b + bary[2] * c - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_t = t;
      best_bary = bary;
    }
  }

  Positions V_;  // copies: a ClosestPointLocator keeps its grid after the mesh is gone
  Triangles T_;
  Vec3 lo_;
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::vector<int>> cells_;
};

namespace {

// Row q of the interpolation of value(v, d) (source vertex v, coordinate d) into out[3q, 3q+3).
template <class Value>
void interpolate_rows(const SurfaceCorrespondence& c, const Value& value, double* out) {
  for (int q = 0; q < c.size(); ++q)
    for (int d = 0; d < 3; ++d)
      out[3 * q + d] = c.barycentric(q, 0) * value(c.corners(q, 0), d) +
                       c.barycentric(q, 1) * value(c.corners(q, 1), d) +
                       c.barycentric(q, 2) * value(c.corners(q, 2), d);
}

}  // namespace

Positions SurfaceCorrespondence::interpolate(const Positions& source_values) const {
  Positions out(size(), 3);
  interpolate_rows(
      *this, [&](int v, int d) { return source_values(v, d); }, out.data());
  return out;
}

void SurfaceCorrespondence::interpolate_difference(const Positions& values, const Positions& minus,
                                                   double* out) const {
  interpolate_rows(
      *this, [&](int v, int d) { return values(v, d) - minus(v, d); }, out);
}

SurfaceCorrespondence identity_correspondence(int num_vertices) {
  SurfaceCorrespondence c;
  c.corners.resize(num_vertices, 3);
  c.barycentric = Positions::Zero(num_vertices, 3);
  c.distance = Eigen::VectorXd::Zero(num_vertices);
  for (int q = 0; q < num_vertices; ++q) {
    c.corners.row(q).setConstant(q);
    c.barycentric(q, 0) = 1.0;
  }
  return c;
}

ClosestPointLocator::ClosestPointLocator(const Mesh& surface) {
  Triangles T = surface.triangulate();
  if (T.rows() == 0)
    throw InputError("closest_point_correspondence: the source surface has no triangles");
  grid_ = std::make_unique<const TriangleGrid>(surface.V, T);
}

ClosestPointLocator::~ClosestPointLocator() = default;
ClosestPointLocator::ClosestPointLocator(ClosestPointLocator&&) noexcept = default;
ClosestPointLocator& ClosestPointLocator::operator=(ClosestPointLocator&&) noexcept = default;

SurfaceCorrespondence ClosestPointLocator::find(const Positions& query) const {
  SurfaceCorrespondence c;
  c.corners.resize(query.rows(), 3);
  c.barycentric.resize(query.rows(), 3);
  c.distance.resize(query.rows());
  // Queries are independent: blocks of them in parallel (each writes its own rows only).
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(query.rows()), 256),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int q = range.begin(); q < range.end(); ++q) {
                        int t = -1;
                        Vec3 bary = Vec3::Zero();
                        double d2 = 0;
                        grid_->query(query.row(q).transpose(), t, bary, d2);
                        c.corners.row(q) = grid_->triangle(t);
                        c.barycentric.row(q) = bary.transpose();
                        c.distance[q] = std::sqrt(d2);
                      }
                    });
  return c;
}

SurfaceCorrespondence closest_point_correspondence(const Positions& query, const Mesh& surface) {
  return ClosestPointLocator(surface).find(query);
}

SurfaceCorrespondence correspond_surfaces(const Positions& warped_target_neutral,
                                          const Mesh& target_neutral, const Mesh& source_neutral) {
  if (target_neutral.num_vertices() == source_neutral.num_vertices() &&
      same_topology(target_neutral, source_neutral))
    return identity_correspondence(target_neutral.num_vertices());
  return closest_point_correspondence(warped_target_neutral, source_neutral);
}

}  // namespace fg
