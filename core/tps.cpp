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

// Evaluates T on the rows of `P` (#n×3, n ≤ kBlockRows) into `out` (#n×3). The kernel matrix is
// built one center (column) at a time so that the loop over points vectorises.
void evaluate_block(const TpsWarp& warp, const Eigen::Ref<const Positions>& P,
                    Eigen::Ref<Positions> out) {
  const Eigen::Index n = P.rows();
  const Eigen::Index C = warp.centers.rows();
  const double inv_scale = 1.0 / warp.scale;
  Eigen::ArrayXd x = (P.col(0).array() - warp.centroid(0)) * inv_scale;
  Eigen::ArrayXd y = (P.col(1).array() - warp.centroid(1)) * inv_scale;
  Eigen::ArrayXd z = (P.col(2).array() - warp.centroid(2)) * inv_scale;
  Eigen::MatrixXd K(n, C);  // #n×#C kernel values ‖x̂ − c_i‖
  for (Eigen::Index c = 0; c < C; ++c) {
    const double cx = warp.centers(c, 0), cy = warp.centers(c, 1), cz = warp.centers(c, 2);
    K.col(c) = ((x - cx).square() + (y - cy).square() + (z - cz).square()).sqrt().matrix();
  }
  out.noalias() = K * warp.kernel_weights;
  for (int a = 0; a < 3; ++a) {
    out.col(a).array() +=
        warp.affine(0, a) + warp.affine(1, a) * x + warp.affine(2, a) * y + warp.affine(3, a) * z;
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
  Rig out;
  out.neutral = with_positions(rig.neutral, apply_tps(warp, rig.neutral.V));
  out.shape_names = rig.shape_names;
  out.regions = rig.regions;
  const int K = rig.num_shapes();
  const Eigen::Index V = rig.num_vertices();

  // Only rows a shape moves need evaluating: elsewhere T(p + 0) − T(p) is exactly zero.
  std::vector<std::vector<Eigen::Index>> moved(static_cast<size_t>(K));
  struct Task {
    int shape;
    size_t first;
    size_t count;
  };
  std::vector<Task> tasks;
  for (int k = 0; k < K; ++k) {
    const Positions& delta = rig.deltas[static_cast<size_t>(k)];
    if (delta.rows() != V) {
      throw InputError("warp_rig: shape '" + rig.shape_names[static_cast<size_t>(k)] + "' has " +
                       std::to_string(delta.rows()) + " rows but the neutral has " +
                       std::to_string(V));
    }
    auto& rows = moved[static_cast<size_t>(k)];
    for (Eigen::Index v = 0; v < V; ++v)
      if (delta(v, 0) != 0.0 || delta(v, 1) != 0.0 || delta(v, 2) != 0.0) rows.push_back(v);
    for (size_t first = 0; first < rows.size(); first += kBlockRows)
      tasks.push_back({k, first, std::min<size_t>(kBlockRows, rows.size() - first)});
  }
  out.deltas.assign(static_cast<size_t>(K), Positions());
  for (int k = 0; k < K; ++k) out.deltas[static_cast<size_t>(k)] = Positions::Zero(V, 3);

  const Positions& neutral = rig.neutral.V;
  const Positions& warped_neutral = out.neutral.V;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tasks.size()), [&](const auto& range) {
    Positions block(kBlockRows, 3), warped(kBlockRows, 3);
    for (size_t t = range.begin(); t != range.end(); ++t) {
      const Task& task = tasks[t];
      const auto& rows = moved[static_cast<size_t>(task.shape)];
      const Positions& delta = rig.deltas[static_cast<size_t>(task.shape)];
      const Eigen::Index n = static_cast<Eigen::Index>(task.count);
      for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::Index v = rows[task.first + static_cast<size_t>(i)];
        block.row(i) = neutral.row(v) + delta.row(v);
      }
      evaluate_block(warp, block.topRows(n), warped.topRows(n));
      Positions& out_delta = out.deltas[static_cast<size_t>(task.shape)];
      for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::Index v = rows[task.first + static_cast<size_t>(i)];
        out_delta.row(v) = warped.row(i) - warped_neutral.row(v);
      }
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
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (final_residual[static_cast<size_t>(i)] > failure) {
      std::ostringstream msg;
      msg << "inverse_tps_displacement: point " << i << " cannot be mapped back (residual "
          << final_residual[static_cast<size_t>(i)] << " after " << options.max_iterations
          << " Newton steps; the warp folds there)";
      throw SolveError(msg.str());
    }
  }
  return q - p;
}

}  // namespace fg
