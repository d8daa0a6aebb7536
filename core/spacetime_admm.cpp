#include "core/spacetime_admm.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace fg {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// The LDLᵀ factorisations of shift_k·I + T for #K shifts at once, one column each: L is unit
// lower triangular with the subdiagonals e (L(f, f−1)) and s (L(f, f−2)), D = diag(d).
struct ShiftedPentadiagonal {
  MatrixXd d, e, s;  // #F×#K

  void factor(const Pentadiagonal& T, const VectorXd& shifts) {
    const Index F = T.main.size(), K = shifts.size();
    d.resize(F, K), e.setZero(F, K), s.setZero(F, K);
    tbb::parallel_for(Index(0), K, [&](Index k) {
      double *dk = d.col(k).data(), *ek = e.col(k).data(), *sk = s.col(k).data();
      for (Index f = 0; f < F; ++f) {
        double pivot = shifts[k] + T.main[f];
        if (f >= 2) {
          sk[f] = T.second[f] / dk[f - 2];
          pivot -= sk[f] * sk[f] * dk[f - 2];
        }
        if (f >= 1) {
          ek[f] = (T.first[f] - (f >= 2 ? sk[f] * ek[f - 1] * dk[f - 2] : 0.0)) / dk[f - 1];
          pivot -= ek[f] * ek[f] * dk[f - 1];
        }
        dk[f] = pivot;
      }
    });
  }

  // x (#F, contiguous) ← (shift_k·I + T)⁻¹ x.
  void solve(Index k, double* x) const {
    const Index F = d.rows();
    const double *dk = d.col(k).data(), *ek = e.col(k).data(), *sk = s.col(k).data();
    for (Index f = 1; f < F; ++f) x[f] -= ek[f] * x[f - 1] + (f >= 2 ? sk[f] * x[f - 2] : 0.0);
    for (Index f = 0; f < F; ++f) x[f] /= dk[f];
    for (Index f = F - 1; f-- > 0;)
      x[f] -= ek[f + 1] * x[f + 1] + (f + 2 < F ? sk[f + 2] * x[f + 2] : 0.0);
  }
};

// Frames are processed in chunks of this many columns, in parallel (enough to amortise the
// products, few enough to balance two to eight threads at 10⁴ frames).
constexpr Index kChunkFrames = 256;

template <class Body>
void for_frame_chunks(Index F, Body&& body) {
  const Index chunks = (F + kChunkFrames - 1) / kChunkFrames;
  tbb::parallel_for(Index(0), chunks, [&](Index chunk) {
    const Index first = chunk * kChunkFrames;
    body(chunk, first, std::min(kChunkFrames, F - first));
  });
}

// The maxima one ADMM step measures, per chunk of frames.
struct StepNorms {
  double primal = 0, dual = 0, x = 0, z = 0;
};

void check_admm_input(const MatrixXd& H, const VectorXd& c, const Pentadiagonal& T,
                      const MatrixXd& G, const MatrixXd& lower, const MatrixXd& upper,
                      const MatrixXd& warm) {
  const Index K = H.rows(), F = G.cols();
  auto fail = [](const std::string& what) { throw InputError("spacetime ADMM: " + what); };
  if (H.cols() != K || c.size() != K || G.rows() != K) fail("H, c and G must have #K rows");
  if (!(c.array() > 0).all()) fail("the smoothing factors c must be > 0");
  if (T.main.size() != F || T.first.size() != F || T.second.size() != F)
    fail("T's diagonals must have #F entries");
  for (const MatrixXd* M : {&lower, &upper, &warm})
    if (M->rows() != K || M->cols() != F) fail("the bounds and the warm start must be #K×#F");
}

}  // namespace

SpacetimeAdmmResult solve_spacetime_admm(const MatrixXd& H, const VectorXd& c,
                                         const Pentadiagonal& T, const MatrixXd& G,
                                         const MatrixXd& lower, const MatrixXd& upper,
                                         const MatrixXd& warm, const SpacetimeAdmmOptions& o) {
  check_admm_input(H, c, T, G, lower, upper, warm);
  const Index K = H.rows(), F = G.cols();
  const VectorXd inv_root = c.cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(inv_root.asDiagonal() * H *
                                                    inv_root.asDiagonal());
  const MatrixXd P = inv_root.asDiagonal() * eig.eigenvectors();  // W = P Y
  const VectorXd& lambda = eig.eigenvalues();
  // ρ between the data term's extreme curvatures (in the C metric); the balancing moves it.
  double rho = std::sqrt(std::max(lambda.minCoeff(), 0.0) * lambda.maxCoeff());
  if (!(rho > 0)) rho = std::max(lambda.maxCoeff(), 1.0);
  ShiftedPentadiagonal banded;
  banded.factor(T, lambda.array() + rho);
  const double relaxation = 1.6;
  const double gradient_scale =
      std::max(G.lpNorm<Eigen::Infinity>(), std::numeric_limits<double>::min());
  const Index chunks = (F + kChunkFrames - 1) / kChunkFrames;
  SpacetimeAdmmResult r;
  MatrixXd& Z = r.W;
  Z = warm.cwiseMax(lower).cwiseMin(upper);
  MatrixXd U = MatrixXd::Zero(K, F), X(K, F), Yt(F, K);  // Yt: the eigencoordinates, #F×#K
  // Yt ← (G + ρC(Z − U))ᵀ P on the frames [first, first + n).
  auto transform_rhs = [&](Index first, Index n) {
    Yt.middleRows(first, n).noalias() =
        (G.middleCols(first, n) +
         rho * c.asDiagonal() * (Z.middleCols(first, n) - U.middleCols(first, n)))
            .transpose() *
        P;
  };
  for_frame_chunks(F, [&](Index, Index first, Index n) { transform_rhs(first, n); });
  std::vector<StepNorms> norms(static_cast<size_t>(chunks));
  int since_balance = 0;
  for (r.iterations = 1; r.iterations <= o.max_iterations; ++r.iterations, ++since_balance) {
    tbb::parallel_for(Index(0), K, [&](Index k) { banded.solve(k, Yt.col(k).data()); });
    for_frame_chunks(F, [&](Index chunk, Index first, Index n) {
      X.middleCols(first, n).noalias() = P * Yt.middleRows(first, n).transpose();
      StepNorms m;
      for (Index f = first; f < first + n; ++f)
        for (Index k = 0; k < K; ++k) {
          const double x = X(k, f), z = Z(k, f);
          const double relaxed = relaxation * x + (1 - relaxation) * z;
          const double z_new = std::clamp(relaxed + U(k, f), lower(k, f), upper(k, f));
          U(k, f) += relaxed - z_new;
          Z(k, f) = z_new;
          m.primal = std::max(m.primal, std::abs(x - z_new));
          m.dual = std::max(m.dual, c[k] * std::abs(z_new - z));
          m.x = std::max(m.x, std::abs(x));
          m.z = std::max(m.z, std::abs(z_new));
        }
      norms[static_cast<size_t>(chunk)] = m;
      transform_rhs(first, n);
    });
    StepNorms m;
    for (const StepNorms& n : norms)
      m = {std::max(m.primal, n.primal), std::max(m.dual, n.dual), std::max(m.x, n.x),
           std::max(m.z, n.z)};
    r.primal_residual = m.primal / std::max({m.x, m.z, std::numeric_limits<double>::min()});
    r.dual_residual = rho * m.dual / gradient_scale;
    if (r.primal_residual <= o.tolerance && r.dual_residual <= o.tolerance) {
      r.converged = true;
      break;
    }
    // Residual balancing: ρ moves by the square root of the residuals' ratio when it is off by
    // more than 5 (OSQP's rule), at most every 10 steps so that the iteration can settle.
    const double ratio = std::sqrt(r.primal_residual /
                                   std::max(r.dual_residual, std::numeric_limits<double>::min()));
    if (since_balance >= 10 && (ratio > 5 || ratio < 0.2)) {
      const double rho_new = rho * std::clamp(ratio, 1e-3, 1e3);
      U *= rho / rho_new;  // the scaled dual, u = y / (ρc)
      rho = rho_new;
      banded.factor(T, lambda.array() + rho);
      for_frame_chunks(F, [&](Index, Index first, Index n) { transform_rhs(first, n); });
      since_balance = 0;
    }
  }
  r.iterations = std::min(r.iterations, o.max_iterations);
  return r;
}

}  // namespace fg
