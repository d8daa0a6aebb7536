// Dense correspondence between two faces for dense residuals: every target vertex gets a point on
// the source surface (a triangle and barycentric coordinates). Where both meshes share their
// topology the correspondence is the identity; otherwise it is the closest point of the
// TPS-warped target (which has the source's proportions) on the source neutral's surface.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "core/mesh.hpp"

namespace fg {

struct SurfaceCorrespondence {
  Triangles corners;         // #Q×3 source vertex indices of the triangle holding each point
  Positions barycentric;     // #Q×3 barycentric coordinates (rows sum to 1, all ≥ 0)
  Eigen::VectorXd distance;  // #Q distance from the query point to its surface point (0: identity)

  int size() const { return static_cast<int>(corners.rows()); }
  // Per-vertex source values (#Vs×3, e.g. frame − neutral) sampled at the #Q points → #Q×3.
  Positions interpolate(const Positions& source_values) const;
  // interpolate(values − minus), bit for bit, written to out (#Q×3 row-major: 3·#Q doubles)
  // without the difference or the result as temporaries.
  void interpolate_difference(const Positions& values, const Positions& minus, double* out) const;
};

// Vertex q ↔ source vertex q, for `num_vertices` vertices.
SurfaceCorrespondence identity_correspondence(int num_vertices);

// For each query point (#Q×3), the closest point on the triangulated `surface`. A uniform grid over
// the triangles keeps this near-linear; exact (not an approximation through nearest vertices).
// Throws InputError if the surface has no triangles.
SurfaceCorrespondence closest_point_correspondence(const Positions& query, const Mesh& surface);

// The search of closest_point_correspondence built once for a surface, for many queries (the
// mirror plane's fit asks the same face a dozen times). Throws InputError if the surface has no
// triangles.
class TriangleGrid;
class ClosestPointLocator {
 public:
  explicit ClosestPointLocator(const Mesh& surface);
  ~ClosestPointLocator();
  ClosestPointLocator(ClosestPointLocator&&) noexcept;
  ClosestPointLocator& operator=(ClosestPointLocator&&) noexcept;

  // For each query point (#Q×3), the closest point on the surface.
  SurfaceCorrespondence find(const Positions& query) const;

 private:
  std::unique_ptr<const TriangleGrid> grid_;
};

// The identity when `source_neutral` and the target have the same vertex count and faces,
// otherwise closest_point_correspondence(warped_target_neutral, source_neutral).
// warped_target_neutral  #Vt×3  the target neutral after the TPS warp onto the source
SurfaceCorrespondence correspond_surfaces(const Positions& warped_target_neutral,
                                          const Mesh& target_neutral, const Mesh& source_neutral);

}  // namespace fg
