#include "core/tps.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/fresh_memory.hpp"

namespace fg {
namespace {

// Points per evaluation block: the block's kernel matrix (#block×#C) stays in L2 cache.
constexpr Eigen::Index kBlockRows = 128;

void require_finite_points(const Positions& P, const std::string& what) {
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    if (!P.row(i).allFinite()) {
      throw InputError("fit_tps: " + what + " marker " + std::to_string(i) +
                       " has a non-finite coordinate");
    }
  }
}

// Evaluates T on the rows of `P` (#n×3) into `out` (#n×3). Points go four at a time through
// every center, the kernel sum accumulated in registers (fixed-size Eigen arrays vectorise, and
// no #n×#C kernel matrix is stored): the sqrt is the only real cost.
void evaluate_block(const TpsWarp& warp, const Eigen::Ref<const Positions>& P,
                    Eigen::Ref<Positions> out) {
  using Lane = Eigen::Array<double, 4, 1>;
  const Eigen::Index n = P.rows();
  const Eigen::Index C = warp.centers.rows();
  const double inv_scale = 1.0 / warp.scale;
  const Eigen::Matrix<double, 3, 4> A = warp.affine.transpose();  // out = A · [1 x̂ ŷ ẑ]
  for (Eigen::Index start = 0; start < n; start += 4) {
    Lane x, y, z;
    for (int l = 0; l < 4; ++l) {
      const Eigen::Index i = std::min(start + l, n - 1);  // the last group repeats its last point
      x[l] = (P(i, 0) - warp.centroid(0)) * inv_scale;
      y[l] = (P(i, 1) - warp.centroid(1)) * inv_scale;
      z[l] = (P(i, 2) - warp.centroid(2)) * inv_scale;
    }
    Lane ox = A(0, 0) + A(0, 1) * x + A(0, 2) * y + A(0, 3) * z;
    Lane oy = A(1, 0) + A(1, 1) * x + A(1, 2) * y + A(1, 3) * z;
    Lane oz = A(2, 0) + A(2, 1) * x + A(2, 2) * y + A(2, 3) * z;
    for (Eigen::Index c = 0; c < C; ++c) {
      const Lane r = ((x - warp.centers(c, 0)).square() + (y - warp.centers(c, 1)).square() +
                      (z - warp.centers(c, 2)).square())
                         .sqrt();
      ox += r * warp.kernel_weights(c, 0);
      oy += r * warp.kernel_weights(c, 1);
      oz += r * warp.kernel_weights(c, 2);
    }
    for (int l = 0; l < 4 && start + l < n; ++l) {
      out(start + l, 0) = ox[l];
      out(start + l, 1) = oy[l];
      out(start + l, 2) = oz[l];
    }
  }
}

// T at a single point (original units).
Eigen::RowVector3d evaluate_point(const TpsWarp& warp, const Eigen::RowVector3d& p) {
  const Eigen::RowVector3d xh = (p - warp.centroid) / warp.scale;
  Eigen::RowVector3d out = warp.affine.row(0) + xh * warp.affine.bottomRows<3>();
  for (Eigen::Index c = 0; c < warp.centers.rows(); ++c)
    out += (xh - warp.centers.row(c)).norm() * warp.kernel_weights.row(c);
  return out;
}

double rms_spread(const Positions& P) {
  const Eigen::RowVector3d centroid = P.colwise().mean();
  return std::sqrt((P.rowwise() - centroid).rowwise().squaredNorm().mean());
}

}  // namespace

Positions TpsWarp::sources() const {
  return (centers * scale).rowwise() + centroid;
}

TpsWarp fit_tps(const Positions& from, const Positions& to, const TpsOptions& options) {
  const Eigen::Index C = from.rows();
  if (to.rows() != C) {
    throw InputError("fit_tps: " + std::to_string(C) + " source markers but " +
                     std::to_string(to.rows()) + " target markers");
  }
  if (C < 4) {
    throw InputError("fit_tps: a 3D thin plate spline needs at least 4 markers, got " +
                     std::to_string(C));
  }
  if (!(options.regularization >= 0.0) || !std::isfinite(options.regularization)) {
    throw InputError("fit_tps: regularization must be a finite value >= 0, got " +
                     std::to_string(options.regularization));
  }
  require_finite_points(from, "source");
  require_finite_points(to, "target");

  TpsWarp warp;
  warp.regularization = options.regularization;
  warp.targets = to;
  warp.centroid = from.colwise().mean();
  warp.scale = rms_spread(from);
  if (!(warp.scale > 0.0)) throw InputError("fit_tps: all source markers coincide");
  warp.centers = (from.rowwise() - warp.centroid) / warp.scale;

  // The affine part needs the markers to span 3D: with unit RMS spread, the smallest singular
  // value over √C is the RMS distance to the best-fitting plane.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(warp.centers));
  const double plane_rms = svd.singularValues()(2) / std::sqrt(static_cast<double>(C));
  if (plane_rms < 1e-8) {
    std::ostringstream msg;
    msg << "fit_tps: the " << C << " source markers are coplanar or collinear (RMS distance to "
        << "their best plane is " << plane_rms * warp.scale
        << "): a 3D warp's affine part is undetermined";
    throw InputError(msg.str());
  }

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(C + 4, C + 4);  // [K + λI, P; Pᵀ, 0]
  for (Eigen::Index i = 0; i < C; ++i) {
    for (Eigen::Index j = i + 1; j < C; ++j) {
      const double r = (warp.centers.row(i) - warp.centers.row(j)).norm();
      if (r < 1e-12 && options.regularization == 0.0) {
        throw InputError("fit_tps: source markers " + std::to_string(i) + " and " +
                         std::to_string(j) + " coincide; remove one or use a regularization > 0");
      }
      A(i, j) = A(j, i) = r;
    }
    A(i, i) = options.regularization;
    A(i, C) = A(C, i) = 1.0;
    for (int a = 0; a < 3; ++a) A(i, C + 1 + a) = A(C + 1 + a, i) = warp.centers(i, a);
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(C + 4, 3);
  rhs.topRows(C) = to;

  // Symmetric indefinite (the zero block): LU with pivoting, then check what it gave.
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  const Eigen::MatrixXd solution = lu.solve(rhs);
  const double residual = (A * solution - rhs).norm();
  if (!solution.allFinite() || residual > 1e-9 * (A.norm() * solution.norm() + rhs.norm())) {
    std::ostringstream msg;
    msg << "fit_tps: the spline system of " << C << " markers is singular (residual " << residual
        << ")";
    throw SolveError(msg.str());
  }
  warp.kernel_weights = solution.topRows(C);
  warp.affine = solution.bottomRows(4);
  return warp;
}

Positions apply_tps(const TpsWarp& warp, const Positions& P) {
  Positions out(P.rows(), 3);
  const Eigen::Index blocks = (P.rows() + kBlockRows - 1) / kBlockRows;
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, blocks), [&](const auto& range) {
    for (Eigen::Index b = range.begin(); b != range.end(); ++b) {
      const Eigen::Index start = b * kBlockRows;
      const Eigen::Index n = std::min(kBlockRows, P.rows() - start);
      evaluate_block(warp, P.middleRows(start, n), out.middleRows(start, n));
    }
  });
  return out;
}

Eigen::Matrix3d tps_jacobian(const TpsWarp& warp, const Eigen::RowVector3d& x) {
  const Eigen::RowVector3d xh = (x - warp.centroid) / warp.scale;
  Eigen::Matrix3d J = warp.affine.bottomRows<3>().transpose();  // J(a,b) = ∂T_a/∂x̂_b
  for (Eigen::Index c = 0; c < warp.centers.rows(); ++c) {
    const Eigen::RowVector3d diff = xh - warp.centers.row(c);
    const double r = diff.norm();
    if (r > 0.0) J += warp.kernel_weights.row(c).transpose() * (diff / r);
  }
  return J / warp.scale;
}

Rig warp_rig(const TpsWarp& warp, const Rig& rig) {
  const int K = rig.num_shapes();
  const Eigen::Index V = rig.num_vertices();
  for (int k = 0; k < K; ++k) {
    if (rig.deltas[static_cast<size_t>(k)].rows() != V) {
      throw InputError("warp_rig: shape '" + rig.shape_names[static_cast<size_t>(k)] + "' has " +
                       std::to_string(rig.deltas[static_cast<size_t>(k)].rows()) +
                       " rows but the neutral has " + std::to_string(V));
    }
  }
  Rig out;
  out.neutral = with_positions(rig.neutral, apply_tps(warp, rig.neutral.V));
  out.shape_names = rig.shape_names;
  out.regions = rig.regions;
  out.description = rig.description;
  // Allocated here, first written inside the parallel loop (no serial zero fill).
  out.deltas.assign(static_cast<size_t>(K), Positions());
  for (Positions& delta : out.deltas) {
    delta.resize(V, 3);
    prepare_fresh_matrix(delta);
  }

  const Positions& neutral = rig.neutral.V;
  const Positions& warped_neutral = out.neutral.V;
  const Eigen::Index blocks = (V + kBlockRows - 1) / kBlockRows;
  // One task per (shape, block of vertices). Only rows the shape moves are evaluated: elsewhere
  // T(p + 0) − T(p) is exactly zero.
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, static_cast<Eigen::Index>(K) * blocks),
                    [&](const auto& range) {
                      Positions moved(kBlockRows, 3), warped(kBlockRows, 3);
                      std::vector<Eigen::Index> rows;
                      rows.reserve(kBlockRows);
                      for (Eigen::Index task = range.begin(); task != range.end(); ++task) {
                        const auto k = static_cast<size_t>(task / blocks);
                        const Eigen::Index first = (task % blocks) * kBlockRows;
                        const Eigen::Index last = std::min(V, first + kBlockRows);
                        const Positions& delta = rig.deltas[k];
                        Positions& out_delta = out.deltas[k];
                        rows.clear();
                        for (Eigen::Index v = first; v < last; ++v) {
                          if (delta(v, 0) != 0.0 || delta(v, 1) != 0.0 || delta(v, 2) != 0.0) {
                            moved.row(static_cast<Eigen::Index>(rows.size())) =
                                neutral.row(v) + delta.row(v);
                            rows.push_back(v);
                          } else {
                            out_delta.row(v).setZero();
                          }
                        }
                        const auto n = static_cast<Eigen::Index>(rows.size());
                        if (n == 0) continue;
                        evaluate_block(warp, moved.topRows(n), warped.topRows(n));
                        for (Eigen::Index i = 0; i < n; ++i)
                          out_delta.row(rows[static_cast<size_t>(i)]) =
                              warped.row(i) - warped_neutral.row(rows[static_cast<size_t>(i)]);
                      }
                    });
  return out;
}

TpsWarp fit_swapped_tps(const TpsWarp& forward) {
  return fit_tps(forward.targets, forward.sources(), TpsOptions{forward.regularization});
}

Positions inverse_tps_displacement(const TpsWarp& forward, const Positions& p, const Positions& r,
                                   const TpsInverseOptions& options, const TpsWarp* swapped) {
  if (p.rows() != r.rows()) {
    throw InputError("inverse_tps_displacement: " + std::to_string(p.rows()) + " rest points but " +
                     std::to_string(r.rows()) + " displacements");
  }
  if (!p.allFinite() || !r.allFinite())
    throw InputError("inverse_tps_displacement: non-finite rest point or displacement");
  TpsWarp own_swapped;
  if (swapped == nullptr) {
    own_swapped = fit_swapped_tps(forward);
    swapped = &own_swapped;
  }
  const Positions goal = apply_tps(forward, p) + r;  // T(p) + r
  Positions q = apply_tps(*swapped, goal);           // first guess of T⁻¹(goal)
  const double size = rms_spread(forward.targets);
  const double tolerance = options.tolerance * size;
  // A point that cannot get this close has no inverse (the warp folds over it).
  const double failure = std::max(tolerance, 1e-7 * size);

  std::vector<double> final_residual(static_cast<size_t>(p.rows()), 0.0);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, p.rows()), [&](const auto& range) {
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      const Eigen::RowVector3d y = goal.row(i);
      Eigen::RowVector3d x = q.row(i);
      Eigen::RowVector3d f = evaluate_point(forward, x) - y;
      double norm = f.norm();
      for (int it = 0; it < options.max_iterations && norm > tolerance; ++it) {
        const Eigen::Matrix3d J = tps_jacobian(forward, x);
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
        Eigen::RowVector3d step;
        if (lu.isInvertible()) {
          step = -lu.solve(f.transpose()).transpose();
        } else {  // fixed-point step through the approximate inverse
          step = evaluate_point(*swapped, y) - evaluate_point(*swapped, y + f);
        }
        // Damping: halve the step until the residual decreases (the kernel has cone points).
        bool improved = false;
        for (int halving = 0; halving < 30; ++halving) {
          const Eigen::RowVector3d x_new = x + step;
          const Eigen::RowVector3d f_new = evaluate_point(forward, x_new) - y;
          if (f_new.norm() < norm) {
            x = x_new;
            f = f_new;
            norm = f_new.norm();
            improved = true;
            break;
          }
          step *= 0.5;
        }
        if (!improved) break;  // at the floating-point floor
      }
      q.row(i) = x;
      final_residual[static_cast<size_t>(i)] = norm;
    }
  });
  int folded = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (final_residual[static_cast<size_t>(i)] > failure) {
      ++folded;
      if (options.closest_where_folded) continue;
      std::ostringstream msg;
      msg << "inverse_tps_displacement: point " << i << " cannot be mapped back (residual "
          << final_residual[static_cast<size_t>(i)] << " after " << options.max_iterations
          << " Newton steps; the warp folds there)";
      throw SolveError(msg.str());
    }
  }
  if (options.folded) *options.folded = folded;
  return q - p;
}

}  // namespace fg
