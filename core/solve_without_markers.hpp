// The bounded solve of some frames of marker data without some of the markers: those markers'
// rows are zeroed in both the basis and the data, so they neither pull nor count. Frames that lack
// the same markers (dropped by the capture, or held out by a validation) are solved in one batch.
#pragma once

#include <Eigen/Core>
#include <map>
#include <vector>

#include "core/shape_weights.hpp"

namespace fg {

// B #3M×#K marker basis (xyz rows per marker), D #3M×#F marker deltas, `markers` the marker
// indices left out. Returns W #F×#K.
Eigen::MatrixXd solve_without_markers(const Eigen::MatrixXd& B, Eigen::MatrixXd D,
                                      const std::vector<int>& markers,
                                      const WeightSolveOptions& options,
                                      const ShapeRelations& relations);
// The same for the columns `frames` of D only: #frames×#K, in `frames`' order.
Eigen::MatrixXd solve_without_markers(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                      const std::vector<int>& markers,
                                      const std::vector<int>& frames,
                                      const WeightSolveOptions& options,
                                      const ShapeRelations& relations);

// The frames of `left_out` (#F lists of the marker indices each frame leaves out, increasing) by
// the markers they leave out: list → its frames, increasing; frames leaving out none are under the
// empty list. Each group is one batch of solve_without_markers.
std::map<std::vector<int>, std::vector<int>> frames_by_left_out_markers(
    const std::vector<std::vector<int>>& left_out);

}  // namespace fg
