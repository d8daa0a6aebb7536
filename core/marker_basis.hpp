// The marker basis B and marker deltas D of the bounded solve (Kim et al. 2011 §3.3): shape and
// frame deltas taken at the markers, as marker-matrix columns.
//
// Marker rows: a marker matrix has 3 rows per marker, xyz interleaved (row 3m + a).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mesh.hpp"
#include "core/region_assignment.hpp"
#include "core/rig.hpp"

namespace fg {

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

// The marker-column `column` (#3M) restricted to `markers`, as a #markers×3 matrix.
Positions marker_rows(const Eigen::Ref<const Eigen::VectorXd>& column,
                      const std::vector<int>& markers);

}  // namespace fg
