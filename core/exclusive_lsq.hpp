// One frame of bounded least squares (core/bounded_lsq.hpp) where, in each exclusive group of
// shapes, at most one weight may be above 0 — exactly, by branch and bound over the groups the
// relaxed solution violates (not by a greedy second pass that zeroes the weaker shape):
//   solve the box relaxation; if a group has two or more weights > 0, branch on it — one child
//   per member, the others' upper bound set to 0 — and recurse; a child whose relaxation is no
//   better than the best exclusive solution found is pruned. The root branches on all its
//   violated groups at once (one leaf per combination of kept members, up to k groups), solving
//   the leaves in order of a lower bound on holding their members at 0 and skipping, unsolved,
//   those whose bound reaches the incumbent; a leaf that violates other groups recurses.
// At most `max_branch_depth` (k) groups are branched on along any path, so at most ∏ |group|
// over k groups relaxations per frame (3⁴ = 81 for k = 4 groups of three; pairs: 2ᵏ). A path
// that still violates a group below depth k keeps each violated group's largest weight
// (greedy) and is not proven optimal: the result then reports the optimality gap against the
// root relaxation, (f − f_relaxed) / |f|, an upper bound on the true gap.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/bounded_lsq.hpp"

namespace fg {

struct ExclusiveOptions {
  int max_branch_depth = 4;  // k
};

struct ExclusiveResult {
  BoundedLsqResult result;       // the best exclusive solution
  double relaxed_objective = 0;  // the root relaxation's (a lower bound)
  bool proven_optimal = true;    // every path ended within depth k
  double gap_bound = 0;          // (objective − relaxed) / |objective| when not proven, else 0
  int relaxations = 0;           // bounded solves run
};

// Indices in `groups` are variables of `solver` (each group ≥ 2 distinct). bt_d, d_squared_norm,
// state and prior as BoundedLsqSolver::solve_projected; lower/upper optional per-frame bounds
// (#K, null: the solver's). The state ends at the best solution (warm start for the next frame).
// Throws InputError when a group member's lower bound is above 0 in every branch that would hold
// it at 0 (the group cannot be exclusive) or an index is out of range.
ExclusiveResult solve_exclusive_frame(const BoundedLsqSolver& solver, const Eigen::VectorXd& bt_d,
                                      double d_squared_norm,
                                      const std::vector<std::vector<int>>& groups,
                                      BoundedLsqState& state, const Eigen::VectorXd* prior,
                                      const ExclusiveOptions& options,
                                      const Eigen::VectorXd* lower = nullptr,
                                      const Eigen::VectorXd* upper = nullptr);

// The groups w violates (two or more members > 0), as indices into `groups`.
std::vector<int> violated_groups(const Eigen::VectorXd& w,
                                 const std::vector<std::vector<int>>& groups);

}  // namespace fg
