// 3D thin plate spline (kernel U(r) = r plus an affine part): the paper's TPS match of the target
// neutral onto the source neutral, its application to points and to whole rigs, and the inverse
// that maps residuals measured in warped space back to the target's proportions.
#pragma once

#include <Eigen/Core>

#include "core/mesh.hpp"
#include "core/rig.hpp"

namespace fg {

struct TpsOptions {
  // λ ≥ 0: smoothing. The fit minimises Σ‖T(x_i) − y_i‖² + λ·(bending energy) in normalised
  // coordinates (so λ does not depend on the mesh's units); it is added to the kernel diagonal.
  // λ = 0 interpolates the markers exactly.
  double regularization = 0.0;
};

// A fitted warp. Points are normalised as x̂ = (x − centroid) / scale before evaluation:
//   T(x) = [1 x̂ᵀ] · affine + Σ_i kernel_weights.row(i) · ‖x̂ − centers.row(i)‖
// The output is in the `to` point set's own units (no output normalisation is needed).
struct TpsWarp {
  Positions centers;         // #C×3 the `from` markers, normalised
  Positions kernel_weights;  // #C×3 one weight vector per center
  Eigen::Matrix<double, 4, 3> affine = Eigen::Matrix<double, 4, 3>::Zero();  // rows 1, x̂, ŷ, ẑ
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();                  // of `from`
  double scale = 1.0;           // RMS distance of `from` to its centroid
  double regularization = 0.0;  // λ used in the fit
  Positions targets;            // #C×3 the `to` markers as given (for the swapped fit)

  int num_centers() const { return static_cast<int>(centers.rows()); }
  // The `from` markers in their original units (#C×3).
  Positions sources() const;
};

// Fits T with T(from_i) ≈ to_i (exactly when λ = 0). `from`, `to`: #C×3, same row count.
// Throws InputError when #C < 4, the sizes differ, a coordinate is not finite, `from` is
// coplanar / collinear (the affine part is undetermined; the message gives the spread of the
// points), or two `from` markers coincide while λ = 0 (the message names both indices).
// Throws SolveError if the LU solve of the (symmetric indefinite) system does not give finite
// weights with a small residual.
TpsWarp fit_tps(const Positions& from, const Positions& to, const TpsOptions& options = {});

// T(P): P #P×3 → #P×3. Vectorised over blocks of points, parallel (TBB) for large P.
Positions apply_tps(const TpsWarp& warp, const Positions& P);

// Jacobian dT/dx at one point x (3-vector, original units): 3×3, J(a,b) = ∂T_a/∂x_b. At a center
// the kernel term of that center is skipped (r is not differentiable at 0).
Eigen::Matrix3d tps_jacobian(const TpsWarp& warp, const Eigen::RowVector3d& x);

// The rig warped by T: neutral' = T(neutral), shape_k' = T(neutral + delta_k), delta_k' =
// shape_k' − neutral'. Rows where delta_k is exactly zero stay exactly zero. Names, faces and
// regions are kept. Parallel over (shape, vertex block).
Rig warp_rig(const TpsWarp& warp, const Rig& rig);

struct TpsInverseOptions {
  int max_iterations = 30;
  // Convergence: ‖T(p + e) − (T(p) + r)‖ ≤ tolerance · (RMS size of the warp's targets).
  double tolerance = 1e-12;
  // Where the warp folds (no inverse exists), keep the point whose image is closest to the goal
  // instead of throwing, and count such points in *folded (when given). Sculpting takes this: an
  // interpolating TPS through sparse markers can fold far from them on strongly different faces.
  bool closest_where_folded = false;
  int* folded = nullptr;
};

// The fit swapped: from the forward warp's targets back to its sources, with the same λ.
// Exact only at the markers (and only when λ = 0); the starting guess of the inverse below.
TpsWarp fit_swapped_tps(const TpsWarp& forward);

// Brings a displacement measured in warped space back through the warp: e such that
// T(p + e) = T(p) + r, i.e. e = T⁻¹(T(p) + r) − p.
//   p  #P×3  rest positions in the `from` space (e.g. the target's rest-pose markers)
//   r  #P×3  displacements in the warped (`to`) space (e.g. residuals at the markers)
// Returns e #P×3. Starts from the swapped fit (`swapped`, or fitted here when null) and runs
// damped Newton steps with the analytic Jacobian (a fixed-point step through the swapped fit where
// the Jacobian is singular), per point until ‖T(p + e) − (T(p) + r)‖ ≤ tolerance · size (size:
// RMS spread of the warp's targets) or no step improves it. Throws SolveError naming the point
// whose residual stays above max(tolerance, 1e-7) · size (the warp folds there, so no inverse
// exists), unless options.closest_where_folded. Parallel over points (TBB).
Positions inverse_tps_displacement(const TpsWarp& forward, const Positions& p, const Positions& r,
                                   const TpsInverseOptions& options = {},
                                   const TpsWarp* swapped = nullptr);

}  // namespace fg
