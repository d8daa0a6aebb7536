// Per-vertex error fields of a retargeted frame, for the editor's heat map on the target: the
// distance to the truth when it is known; else, for a full-mesh source, to the source's warped
// expression delta; else the held-out marker error at the markers (spread over the face with
// HarmonicSpread by the caller: held_out_marker_distances in retarget_stages.hpp).
#pragma once

#include <Eigen/Core>

#include "core/mesh.hpp"
#include "core/retarget_stages.hpp"
#include "core/rig.hpp"

namespace fg {

// Which evidence a field rests on, best first.
enum class ErrorFieldKind { Truth, SourceDelta, HeldOutMarkers };
const char* describe(ErrorFieldKind kind);  // "distance to the truth", ...

// #V: ‖A_v − B_v‖ for rows of A and B (#V×3 each). Throws InputError on a row-count mismatch.
Eigen::VectorXd vertex_distances(const Positions& A, const Positions& B);

// #V_target: frame f's error against the source, at each target vertex: the deformed rig's
// expression delta with weights w (#K, deformed's shapes) against the source's delta at the
// vertex's corresponding point (dense.delta(f)), in deformed-target (source) units.
Eigen::VectorXd source_delta_errors(const DenseSource& dense, const Rig& deformed,
                                    const Eigen::VectorXd& w, int frame);

}  // namespace fg
