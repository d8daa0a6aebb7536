// The whole shot as one bounded least-squares problem (spacetime smoothing without lag):
//
//   min_W  Σ_f ½ w_fᵀ H w_f − g_fᵀ w_f
//          + ½ s₂ Σ_f ‖w_{f−1} − 2 w_f + w_{f+1}‖²_{C Ω_f}  + ½ s₁ Σ_f ‖w_f − w_{f−1}‖²_C
//   s.t.   lo_f ≤ w_f ≤ hi_f  for every frame f
//
// with W = [w_0 … w_{F−1}] (#K×#F). H (#K×#K, e.g. BᵀB + λI + symmetry terms) is the same for
// every frame, so the Hessian is block pentadiagonal: H on the diagonal blocks and multiples of
// the diagonal C = diag(c) (per-shape smoothing factors, ‖x‖²_C = xᵀCx) and Ω_f (per-shape,
// per-frame factors, all 1 unless given) off it.
//
// With Ω uniform and C ≻ 0, ADMM (core/spacetime_admm.hpp: the Hessian decouples into #K banded
// systems, a step is two #K×#K by #K×#F products and #K banded solves) first brings the warm start
// near the optimum and its bound set. Then a few primal-dual active set steps (Hintermüller, Ito &
// Kunisch 2003: the bound set predicted by a diagonally scaled gradient step, then the exact
// minimiser on that face; stopped when they stop converging, they can cycle) and a projected Newton
// method (Bertsekas 1982: the same predicted bound set, the reduced Newton step to the minimiser on
// that face, Armijo search along the projection arc) find the bound set exactly and finish. Every
// Newton system is solved exactly by a block-pentadiagonal Cholesky factorisation of the free
// variables (O(F·n³) for n free variables per frame, memory 2·n² doubles per frame, about 1 s at
// 10⁴ frames × 53 shapes: it is most of the time). It stops at a relative KKT residual below
// `tolerance`. On the ICT capture at 10⁴ frames × 53 shapes: 28 ADMM steps, 10 exact steps, KKT
// 2e-15 (bench_spacetime).
//
// Causal (live) mode: frame t is the solution of the window [t−2, t+L] with frames before t held
// at what was output for them — a latency of L frames (L/fps seconds).
#pragma once

#include <Eigen/Core>

namespace fg {

struct SpacetimeOptions {
  double second_difference = 0.0;  // s₂ ≥ 0
  double first_difference = 0.0;   // s₁ ≥ 0
  double tolerance = 1e-10;        // relative KKT residual to reach (see SpacetimeResult)
  int max_iterations = 100;        // projected Newton steps
  int max_pdas_iterations = 20;    // primal-dual active set steps before them (fewer if they cycle)
  // With Ω uniform (smoothing_weight empty), every c_k > 0 and some smoothing: ADMM
  // (core/spacetime_admm.hpp, cheap steps) brings the warm start near the optimum first and the
  // exact steps above finish from there. Off: the exact steps from the warm start.
  bool admm = true;
  // ADMM's relative primal and dual residuals at the hand-over. On the ICT capture at 2000
  // frames, 1e-3 / 1e-4 / 1e-5 took 18 / 28 / 342 ADMM steps, then 19 / 10 / 9 exact steps:
  // 3.9 / 2.3 / 2.8 s. Any value gives the same answer; only the time changes.
  double admm_tolerance = 1e-4;
  // At most this many ADMM steps, and never more than #K: about one exact step's work (the exact
  // steps certify whatever it hands over).
  int max_admm_iterations = 1000;
};

struct SpacetimeProblem {
  Eigen::MatrixXd H;             // #K×#K symmetric positive definite
  Eigen::MatrixXd G;             // #K×#F linear terms g_f (e.g. Bᵀd_f)
  Eigen::MatrixXd lower, upper;  // #K×#F bounds per frame (lower = upper holds a weight)
  // #K per-shape factors c_k on the smoothing terms, ½ s₂ c_k ‖Δ²w_k‖² (empty: all 1); e.g.
  // H_kk / mean(H_kk), so that every shape is smoothed to the same cutoff frequency.
  Eigen::VectorXd smoothing_scale;
  // #K×#F factors ω on the second-difference rows, ½ s₂ c_k Σ_f ω_kf (w_k,f−1 − 2w_kf + w_k,f+1)²
  // with the row centred at frame f (columns 0 and F−1 are unused); empty: all 1. A robust
  // (iteratively reweighted) smoothing lowers them where the motion is an event, not noise.
  Eigen::MatrixXd smoothing_weight;
  double constant = 0.0;  // added to the reported objective (e.g. ½‖D‖²)
};

struct SpacetimeResult {
  Eigen::MatrixXd W;  // #K×#F
  double objective = 0.0;
  // ‖projected gradient‖∞ / max(‖G‖∞, tiny): the KKT conditions' violation relative to the
  // gradient at W = 0.
  double kkt_residual = 0.0;
  int iterations = 0;       // primal-dual active set and projected Newton steps
  int admm_iterations = 0;  // ADMM steps before them
  bool converged = false;
};

// warm: #K×#F start (clamped into the bounds; null: the bounds' midpoint clamped to 0). Throws
// InputError on wrong sizes, non-finite input, lower > upper or negative s₁, s₂.
SpacetimeResult solve_spacetime_lsq(const SpacetimeProblem& problem,
                                    const SpacetimeOptions& options,
                                    const Eigen::MatrixXd* warm = nullptr);

// The objective above at W (#K×#F), without the bounds.
double spacetime_objective(const SpacetimeProblem& problem, const SpacetimeOptions& options,
                           const Eigen::MatrixXd& W);

// Causal mode with a lookahead of `lookahead` ≥ 0 frames (the latency). Each window is solved to
// the same tolerance; the result's kkt_residual is the worst window's.
SpacetimeResult solve_spacetime_causal(const SpacetimeProblem& problem,
                                       const SpacetimeOptions& options, int lookahead);

}  // namespace fg
