// Supplemental blendshapes (Kim et al. 2011 §3.3): the building blocks the retarget pipeline
// (core/retarget.hpp) strings together — which shapes and vertices belong to which region, the
// marker basis B and marker deltas d of the bounded solve, residuals at markers or on the whole
// surface, grouping of residuals for the clustered strategy, and the sculpting of a residual into
// a new shape on the target rig (inverse warp, then the linear shell).
//
// Marker rows: a marker matrix has 3 rows per marker, xyz interleaved (row 3m + a).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/linear_shell.hpp"
#include "core/markers.hpp"
#include "core/rig.hpp"
#include "core/surface_correspondence.hpp"
#include "core/tps.hpp"

namespace fg {

// The markers of each region, in the MarkerSet's order.
struct MarkerRegions {
  std::vector<std::string> names;         // #R region names, in order of first appearance
  std::vector<std::vector<int>> markers;  // #R lists of marker indices
  std::vector<int> marker_region;         // #M region index of each marker

  int size() const { return static_cast<int>(names.size()); }
  // Marker-matrix rows (3 per marker) of region r, ascending.
  std::vector<int> rows(int r) const;
};

MarkerRegions marker_regions(const MarkerSet& markers);

// Per-vertex regions of the target, named as the markers' regions. Uses `rig.regions` when it is
// present (every marker region must exist there, else InputError naming the region); otherwise
// each vertex takes the region of its nearest target marker (Euclidean, on the neutral).
Regions target_vertex_regions(const Rig& rig, const MarkerSet& markers,
                              const MarkerRegions& regions);

// Regions a shape belongs to. A shape's energy in region r is Σ‖delta_k‖² over r's markers; it
// belongs to the region holding most energy and to every other region holding at least
// `shared_fraction` × that maximum (so 1 keeps each shape in one region, 0 puts every moving shape
// everywhere). A shape that does not move any marker belongs to no region (its weight stays 0).
// marker_vertices  #M vertex of each marker on `rig`.  Returns #K sorted region lists.
// The same for one shape's delta (#V×3).
std::vector<int> shape_regions_of(const Positions& delta, const std::vector<int>& marker_vertices,
                                  const MarkerRegions& regions, double shared_fraction);
std::vector<std::vector<int>> assign_shapes_to_regions(const Rig& rig,
                                                       const std::vector<int>& marker_vertices,
                                                       const MarkerRegions& regions,
                                                       double shared_fraction);

// B  #3M×#K: column k = delta_k at the markers. With `shape_regions` (#K lists), rows of markers
// in regions shape k does not belong to are zero — the per-region matrices B_r of the paper's
// local model, stacked into one block solve; pass an empty list for the full (unmasked) matrix.
Eigen::MatrixXd marker_basis(const Rig& rig, const std::vector<int>& marker_vertices,
                             const MarkerRegions& regions,
                             const std::vector<std::vector<int>>& shape_regions = {});
// One column of it (#3M) for a shape's delta (#V×3): masked to `regions_of_shape` (the shape's
// region list), or unmasked when that is null.
Eigen::VectorXd marker_basis_column(const Positions& delta, const std::vector<int>& marker_vertices,
                                    const MarkerRegions& regions,
                                    const std::vector<int>* regions_of_shape);

// D  #3M×#F: column f = frame_markers[f] − neutral_markers (each #M×3), the d vectors.
Eigen::MatrixXd marker_delta_columns(const std::vector<Positions>& frame_markers,
                                     const Positions& neutral_markers);

// RMS and maximum over markers of the per-marker error norm, for marker-matrix column `error`
// (#3M) restricted to `markers` (indices; all markers when empty).
struct ErrorStats {
  double rms = 0;
  double max = 0;
};
ErrorStats marker_error_stats(const Eigen::Ref<const Eigen::VectorXd>& error,
                              const std::vector<int>& markers = {});
// The same over rows of a #N×3 error field (all rows when empty).
ErrorStats point_error_stats(const Positions& error, const std::vector<int>& rows = {});

// Keeps a fit's marker error within a slack of an anchor's, frame by frame. For frame f (rows f
// of W_anchor and W_fit, #F×#K, both inside the weight box), the point of the segment
// w(t) = w_anchor + t·(w_fit − w_anchor), t ∈ [0, 1], with the largest t whose marker error
// ‖D_f − B w(t)‖ is at most (1 + slack)·‖D_f − B w_anchor‖ (t = 1 when w_fit already is; a
// closed-form root of the quadratic in t). When w_fit minimises a convex objective over the box
// (the dense fit), that objective does not increase with t, so this is the best point for it on the
// segment. B #3M×#K unmasked marker basis (marker_basis with no shape regions), D #3M×#F.
// Returns #F×#K. Throws InputError on mismatched sizes or slack < 0.
Eigen::MatrixXd limit_marker_error(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                   const Eigen::MatrixXd& W_anchor, const Eigen::MatrixXd& W_fit,
                                   double slack);

// The marker-column `column` (#3M) restricted to `markers`, as a #markers×3 matrix.
Positions marker_rows(const Eigen::Ref<const Eigen::VectorXd>& column,
                      const std::vector<int>& markers);

// Dense residual on expression deltas at target vertices `vertices`:
//   (source frame − source neutral)(c(v)) − (prediction − deformed target neutral)(v)
// source_delta  #Vs×3 source frame − source neutral; predicted_delta  #Vt×3 deformed-target
// prediction − deformed-target neutral; `correspondence` maps target vertices onto the source.
// Returns #vertices×3. Taking deltas matters: the two neutrals agree only at the markers.
Positions dense_expression_residual(const SurfaceCorrespondence& correspondence,
                                    const Positions& source_delta, const Positions& predicted_delta,
                                    const std::vector<int>& vertices);

// Groups the columns of `residuals` (#N×#C, one residual per candidate) into at most `k`
// clusters by direction (spherical k-means: cosine similarity, seeded by farthest point from the
// largest residual, deterministic), and returns per cluster the candidate with the largest norm:
// its residual, taken at weight ≤ 1, spans the others'. Zero columns are never chosen. Sorted by
// decreasing norm.
std::vector<int> cluster_representatives(const Eigen::MatrixXd& residuals, int k,
                                         int iterations = 25);

// A region's sculpting tools, built once and reused for every new shape of that region: the shell
// on the target's rest pose with the region's constrained vertices, and their rest positions.
struct RegionSculptor {
  int region = -1;
  std::vector<int> constrained;  // #C target vertices where the residual is prescribed
  Positions rest_points;         // #C×3 their positions on the target's rest pose
  LinearShell shell;
};

// region_vertices: target vertices of the region; constrained: #C vertices prescribed.
RegionSculptor make_region_sculptor(const Mesh& target_neutral, int region,
                                    const std::vector<int>& region_vertices,
                                    const std::vector<int>& constrained,
                                    const ShellOptions& options);

// The new shape's delta on the target rig (#V×3): the residual measured on the deformed target
// (#C×3, rows of sculptor.constrained) brought back to the target's proportions by the inverse
// warp, e = T⁻¹(T(p) + r) − p at the rest points, then spread by the shell. Where the warp
// folds, the closest point is taken (TpsInverseOptions::closest_where_folded).
Positions sculpt_supplemental_delta(const RegionSculptor& sculptor, const TpsWarp& warp,
                                    const TpsWarp& swapped, const Positions& deformed_residual);

// A new shape's delta on the target rig (#V×3) from a residual known at markers only, with the
// target's own shapes as the prior for the field between them: the non-negative combination c of
// `shapes` (indices into both rigs) whose deformed deltas best match the residual at the markers,
//   min_c ‖Σ_k c_k deformed_k(markers) − residual‖² + l2·mean(diag)·‖c‖²,  c ≥ 0,
// taken on the target's deltas, Σ_k c_k target_k. A combination of the rig's expressions moves the
// skin between the markers the way the rig does, where a shell only interpolates them; what no
// combination explains stays in the residual (for later shapes, or unexplained).
// marker_vertices  #Mr target vertices of the markers;  residual  #Mr×3 in the deformed space.
// Returns zero when `shapes` is empty.
Positions target_delta_field(const Rig& target, const Rig& deformed, const std::vector<int>& shapes,
                             const std::vector<int>& marker_vertices, const Positions& residual,
                             double l2);

// The warped twin of a target delta (#V×3) on the deformed rig: T(n + delta) − T(n), with
// `warped_neutral` = T(n) (#V×3). Rows where delta is zero stay exactly zero.
Positions warp_delta(const TpsWarp& warp, const Positions& neutral, const Positions& warped_neutral,
                     const Positions& delta);

}  // namespace fg
