// The marker-error guard of the dense fit: a fit pulled back towards its anchor, frame by frame,
// until its marker error is within a slack of the anchor's.
#pragma once

#include <Eigen/Core>

namespace fg {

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

}  // namespace fg
