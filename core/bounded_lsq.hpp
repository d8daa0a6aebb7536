// Bounded-variable least squares for blendshape weights (the paper's NNLS step, generalised):
//
//   min_w  ½‖B w − d‖² + ½λ‖w − w_prior‖² + ½μ‖w − w_prev‖² + α·Σ w_k   s.t. lo ≤ w ≤ hi
//
// solved by a primal active-set method on the Gram matrix H = BᵀB + (λ+μ)I, formed once per
// rig. The Cholesky factor of the free variables' block H_FF is updated incrementally (one row
// appended when a variable is freed, a rank-one update when one is bound), never refactored per
// step, and it is carried from frame to frame together with the active set (warm start).
//
// Rank deficiency (λ = μ = 0 with rank-deficient B, or more shapes than rows): a variable whose
// column is linearly dependent on the free ones is never added to the factor; instead the solver
// moves along the null direction it opens (along which the objective is linear and decreasing)
// until a bound blocks, then swaps. It terminates at a KKT point (one of the minimisers; which one
// depends on the path). λ > 0 makes the minimiser unique.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace fg {

struct BoundedLsqOptions {
  double lower = 0.0;            // bound for every variable unless lower_bounds is given
  double upper = 1.0;            // bound for every variable unless upper_bounds is given
  Eigen::VectorXd lower_bounds;  // #K per-variable bounds (optional; empty: `lower`)
  Eigen::VectorXd upper_bounds;  // #K per-variable bounds (optional; empty: `upper`)
  double l2 = 0.0;               // λ ≥ 0: pull towards the prior (zero when no prior is given)
  double temporal = 0.0;  // μ ≥ 0: pull towards the previous frame's weights (sequences only)
  double l1 = 0.0;  // α ≥ 0: sparsity, α·Σ w (requires lo ≥ 0, where it equals α‖w‖₁)
  int max_iterations = 0;  // active-set changes per solve; 0: 10·#K + 50
  // A variable is linearly dependent on the free set when its new Cholesky pivot² falls below
  // dependency_tolerance · H_kk.
  double dependency_tolerance = 1e-11;
};

struct BoundedLsqResult {
  Eigen::VectorXd w;                // #K
  double objective = 0.0;           // the full objective above at w
  double projected_gradient = 0.0;  // ‖projected gradient‖∞ at w (absolute)
  int iterations = 0;               // active-set changes
  bool converged = false;           // KKT reached within max_iterations
};

class BoundedLsqSolver;

// Warm-start state carried between consecutive frames: the previous weights, the active set and
// the free block's Cholesky factor. Default-constructed = cold start.
class BoundedLsqState {
 public:
  BoundedLsqState();
  ~BoundedLsqState();
  BoundedLsqState(const BoundedLsqState&);
  BoundedLsqState& operator=(const BoundedLsqState&);
  BoundedLsqState(BoundedLsqState&&) noexcept;
  BoundedLsqState& operator=(BoundedLsqState&&) noexcept;

  bool empty() const;
  // The weights of the last solved frame (#K; empty before the first solve).
  const Eigen::VectorXd& weights() const;

  struct Impl;  // defined in bounded_lsq.cpp

 private:
  friend class BoundedLsqSolver;
  std::unique_ptr<Impl> impl_;
};

class BoundedLsqSolver {
 public:
  // B  #rows×#K  one column per shape (e.g. shape deltas at the markers, xyz interleaved).
  // Throws InputError on an empty or non-finite B, negative λ/μ/α, lo > hi, wrong bound sizes,
  // α > 0 with lo < 0, or a zero column of B while λ = μ = 0 and α = 0 (the weight would be
  // undetermined — it is well defined as soon as one of them is positive).
  explicit BoundedLsqSolver(const Eigen::MatrixXd& B, BoundedLsqOptions options = {});

  int num_rows() const { return static_cast<int>(B_.rows()); }
  int num_variables() const { return static_cast<int>(B_.cols()); }
  const BoundedLsqOptions& options() const { return options_; }
  const Eigen::MatrixXd& matrix() const { return B_; }  // B  #rows×#K
  const Eigen::MatrixXd& gram() const { return H_; }    // H = BᵀB + (λ+μ)I  #K×#K
  const Eigen::VectorXd& lower() const { return lo_; }  // #K bounds in use
  const Eigen::VectorXd& upper() const { return hi_; }
  // diag(H₀⁻¹) #K for H₀ = BᵀB + λI (the Gram matrix without the temporal term); +∞ entries
  // when H₀ is singular or too ill-conditioned to invert reliably. Holding the weight w_k of a
  // minimiser at 0 raises the objective by at least ½·w_k² / (H₀⁻¹)_kk (weak duality with the
  // minimiser's multipliers; any box and temporal term only raise it), which lets an exclusive
  // search skip branches that cannot win (core/exclusive_lsq).
  const Eigen::VectorXd& inverse_gram_diagonal() const { return inverse_diagonal_; }
  // H₀⁻¹ itself (#K×#K), empty where the diagonal above is +∞: holding a set S of a minimiser's
  // weights at 0 raises the objective by at least ½·w_Sᵀ((H₀⁻¹)_SS)⁻¹w_S (the least ½dᵀH₀d over
  // the moves d with d_S = −w_S).
  const Eigen::MatrixXd& inverse_gram() const { return inverse_; }

  // One frame, stateless. d #rows; warm #K start (clamped into the box; null: cold start);
  // prior #K (null: zero); previous #K the w_{t−1} of the temporal term (null: the term is off
  // for this frame). Throws InputError on wrong sizes or non-finite input.
  BoundedLsqResult solve(const Eigen::VectorXd& d, const Eigen::VectorXd* warm = nullptr,
                         const Eigen::VectorXd* prior = nullptr,
                         const Eigen::VectorXd* previous = nullptr) const;

  // One frame of a sequence: warm-started from `state` (its weights, active set and factor; the
  // temporal term uses its weights as w_{t−1}), which is then updated to this frame.
  BoundedLsqResult solve(const Eigen::VectorXd& d, BoundedLsqState& state,
                         const Eigen::VectorXd* prior = nullptr) const;

  // Same with Bᵀd already computed (bt_d #K), e.g. by one matrix product for many frames;
  // d_squared_norm = ‖d‖² only enters the reported objective.
  BoundedLsqResult solve_projected(const Eigen::VectorXd& bt_d, double d_squared_norm,
                                   BoundedLsqState& state,
                                   const Eigen::VectorXd* prior = nullptr) const;

  // Same with per-solve bounds (#K each; null: the solver's) in place of the solver's, e.g. a
  // branch of an exclusive group holding some weights at 0. The warm state is conformed to them
  // (its factor rebuilt when its free set changes). Throws InputError on wrong sizes or lo > hi.
  BoundedLsqResult solve_projected_within(const Eigen::VectorXd& bt_d, double d_squared_norm,
                                          BoundedLsqState& state, const Eigen::VectorXd* prior,
                                          const Eigen::VectorXd* lower,
                                          const Eigen::VectorXd* upper) const;

  // The objective above at w for data d (prior/previous null: those terms are zero).
  double objective(const Eigen::VectorXd& w, const Eigen::VectorXd& d,
                   const Eigen::VectorXd* prior = nullptr,
                   const Eigen::VectorXd* previous = nullptr) const;

 private:
  BoundedLsqResult run(const Eigen::VectorXd& bt_d, double d_squared_norm, BoundedLsqState& state,
                       const Eigen::VectorXd* prior, const Eigen::VectorXd* previous,
                       const Eigen::VectorXd* lower, const Eigen::VectorXd* upper) const;

  Eigen::MatrixXd B_;                 // #rows×#K
  Eigen::MatrixXd H_;                 // #K×#K  BᵀB + (λ+μ)I
  Eigen::MatrixXd H_no_temporal_;     // #K×#K  BᵀB + λI (frames without a previous one)
  Eigen::VectorXd inverse_diagonal_;  // #K diag(H_no_temporal_⁻¹)
  Eigen::MatrixXd inverse_;           // H_no_temporal_⁻¹, or empty
  Eigen::VectorXd lo_, hi_;
  BoundedLsqOptions options_;
};

struct BoundedLsqBatchOptions {
  // Frames per chunk. Chunks run in parallel (TBB); inside a chunk each frame warm-starts from the
  // previous one. The split depends on the frame count only, so results do not depend on the
  // number of threads. With μ > 0 the frames form one causal sequence and run in order.
  int chunk_frames = 128;
  const Eigen::MatrixXd* priors = nullptr;  // #K×#F optional, one prior per frame
};

struct BoundedLsqBatchResult {
  Eigen::MatrixXd W;           // #F×#K weights, one row per frame (as fg::Weights::W)
  Eigen::VectorXd objective;   // #F
  Eigen::VectorXi iterations;  // #F
  int unconverged_frames = 0;  // frames that hit max_iterations
};

// All frames of D (#rows×#F, one frame per column). Throws InputError on wrong sizes.
BoundedLsqBatchResult solve_bounded_lsq_batch(const BoundedLsqSolver& solver,
                                              const Eigen::MatrixXd& D,
                                              const BoundedLsqBatchOptions& options = {});

}  // namespace fg
