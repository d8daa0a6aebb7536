// ADMM for the spacetime problem when its temporal term is one pentadiagonal T for every shape,
// scaled per shape by c_k (SpacetimeProblem with smoothing_weight empty):
//
//   min_W  Σ_f ½ w_fᵀ H w_f − g_fᵀ w_f + ½ tr(C W T Wᵀ)   s.t.  lo ≤ W ≤ hi,   C = diag(c) ≻ 0.
//
// The Hessian is I⊗H + T⊗C. With the generalised eigendecomposition C^{−½} H C^{−½} = QΛQᵀ and
// W = C^{−½} Q Y, it becomes #K independent pentadiagonal #F×#F matrices Λ_k I + T. ADMM with
// the C-weighted penalty ρ‖W − Z‖²_C keeps that decoupling: the unconstrained step is two
// #K×#K by #K×#F products and #K banded solves (factored once per ρ), the constrained step a
// clamp. It finds the bound set cheaply; it is not an exact solver (its tail is linear), so
// solve_spacetime_lsq polishes its answer with exact Newton steps and certifies the KKT residual.
// ρ is balanced between the primal and dual residuals (Boyd et al. 2011, §3.4.1; OSQP's rule)
// and the steps are over-relaxed by 1.6.
#pragma once

#include <Eigen/Core>

namespace fg {

// A symmetric pentadiagonal #F×#F matrix by its diagonals (#F each): main[f] = T(f, f),
// first[f] = T(f, f−1), second[f] = T(f, f−2) (first[0], second[0], second[1] unused).
struct Pentadiagonal {
  Eigen::VectorXd main, first, second;
};

struct SpacetimeAdmmOptions {
  // Stops when the primal residual ‖W − Z‖∞ / max(‖Z‖∞, ‖W‖∞) and the dual residual
  // ρ‖C(Z − Z_previous)‖∞ / ‖G‖∞ are both below it.
  double tolerance = 1e-5;
  int max_iterations = 1000;
};

struct SpacetimeAdmmResult {
  Eigen::MatrixXd W;  // #K×#F, inside the bounds (the clamped iterate Z)
  int iterations = 0;
  double primal_residual = 0.0, dual_residual = 0.0;  // relative, as the tolerance
  bool converged = false;
};

// H #K×#K symmetric positive definite, c #K factors > 0, T #F×#F (positive semidefinite), G, lower,
// upper, warm #K×#F (warm: the start, clamped into the bounds). Throws InputError when c is not
// positive or the sizes disagree.
SpacetimeAdmmResult solve_spacetime_admm(const Eigen::MatrixXd& H, const Eigen::VectorXd& c,
                                         const Pentadiagonal& T, const Eigen::MatrixXd& G,
                                         const Eigen::MatrixXd& lower, const Eigen::MatrixXd& upper,
                                         const Eigen::MatrixXd& warm,
                                         const SpacetimeAdmmOptions& options);

}  // namespace fg
