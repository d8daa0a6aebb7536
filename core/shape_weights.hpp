// Blendshape weights of every frame: the bounded solve the NNLS Solve stage runs, with the rig
// description's per-shape limits, gains, inactive shapes, exclusive groups and symmetry pairs
// (core/rig_description.hpp), frame by frame or as one spacetime problem (core/spacetime_lsq.hpp).
#pragma once

#include <Eigen/Core>

#include "core/rig_description.hpp"

namespace fg {

// Strengths are relative to the mean diagonal of BᵀB (over the shapes that move the rows).
struct WeightSolveOptions {
  double l2 = 1e-6;       // pull towards the rest weights
  double temporal = 0.0;  // per-frame solve: pull towards the previous frame's weights
  // Exclusive groups of the relations, exact per frame (core/exclusive_lsq.hpp) up to
  // max_branch_depth branched groups.
  bool exclusive = false;
  int max_branch_depth = 4;
  double symmetry = 0.0;  // soft ½·s·weight·(w_left − w_right)² per symmetry pair
  // Spacetime smoothing: ½·s₂‖second time difference‖² (+ ½·s₁‖first difference‖²) over the
  // whole shot, solved as one bounded problem; 0 and 0: frame by frame.
  double smoothing = 0.0;
  double smoothing_first = 0.0;
  // ... or, added to `smoothing`, the s₂ that halves a component of this frequency (Hz) at the
  // frame rate fps: s₂ = (2π·hz/fps)⁻⁴ (the same cutoff at any frame rate).
  double smoothing_hz = 0.0;
  double fps = 0.0;
  // Offline smoothing with Huber's penalty on the second differences (iteratively reweighted):
  // curvature beyond what the marker noise explains is kept (blinks keep their peaks), the rest
  // is smoothed as before. Not applied in causal mode.
  bool robust_smoothing = false;
  int lookahead = -1;  // < 0: offline (whole shot); ≥ 0: causal, latency of that many frames
  double tolerance = 1e-10;  // spacetime: relative KKT residual
};

struct WeightSolveReport {
  double kkt_residual = 0.0;     // spacetime: the solve's relative KKT residual
  int newton_iterations = 0;     // spacetime: Newton steps over all rounds
  int smooth_rounds = 0;         // spacetime solves (more than 1 when exclusivity re-solved)
  int exclusive_violations = 0;  // (frame, group) pairs with two members > 0 in the result
  int frames_not_proven = 0;     // frames whose exclusive branch search stopped at depth k
  double worst_gap_bound = 0.0;  // their largest optimality-gap bound
  int relaxations = 0;           // bounded solves of the exclusive search
  int robust_reweights = 0;      // robust smoothing: reweighted spacetime solves
};

// The relative second-difference strength s₂ whose filter halves a component of frequency hz
// (Hz) at frame rate fps (for a shape alone: s₂·(2π·hz/fps)⁴ = 1).
double smoothing_for_cutoff(double hz, double fps);

// Weights W (#F×#K) of every frame of D (#rows×#F, one frame per column) with basis B
// (#rows×#K, one column per shape), each output weight within relations' [lower, upper]:
//   min ½‖B w − d‖² + ½λ‖w − w_rest‖² + ½μ‖w − w_prev‖² + symmetry + smoothing  over the output
//   weights u, where the fitted weight is w = (u − offset) / multiplier and w_rest = 0 (gains
//   folded into the objective, so u never leaves its bounds).
// Shapes whose column is zero, and inactive ones, are held at clamp(offset, lower, upper).
// relations.size() must be #K (throws InputError otherwise). With the default limits and no
// relation or smoothing switched on, the result is the plain bounded solve in [0, 1], bit for bit.
//
// Exclusivity with smoothing: each frame's branch is chosen by the exact per-frame search, the
// losing members are held at 0 in the spacetime solve, and a group the smooth solve activates
// twice is held by its larger weight and solved again (no optimality proof across frames).
//
// warm (#F×#K, optional): where the spacetime solve starts instead of the per-frame weights, e.g.
// the solve at a nearby cutoff (the same minimiser to the tolerance, sooner). Ignored frame by
// frame.
Eigen::MatrixXd solve_shape_weights(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                    const WeightSolveOptions& options,
                                    const ShapeRelations& relations,
                                    WeightSolveReport* report = nullptr,
                                    const Eigen::MatrixXd* warm = nullptr);

}  // namespace fg
