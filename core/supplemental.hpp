// Supplemental blendshapes (Kim et al. 2011 §3.3): the sculpting of a residual into a new shape on
// the target rig (inverse warp, then the linear shell, or a combination of the rig's own shapes).
// The other building blocks the retarget pipeline (core/retarget.hpp) strings together have files
// of their own: core/region_assignment.hpp, core/marker_basis.hpp, core/error_stats.hpp,
// core/limit_marker_error.hpp, core/dense_expression_residual.hpp,
// core/cluster_representatives.hpp.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/linear_shell.hpp"
#include "core/mesh.hpp"
#include "core/rig.hpp"
#include "core/tps.hpp"

namespace fg {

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
