#include "core/spacetime_lsq.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/spacetime_admm.hpp"

namespace fg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The temporal matrices of s₂ D₂ᵀ Ω D₂ + s₁ D₁ᵀD₁, one pentadiagonal #F×#F matrix per shape k
// (times c_k), by their diagonals: t0(k, f) = T_k(f, f), t1(k, f) = T_k(f, f−1),
// t2(k, f) = T_k(f, f−2). Ω holds the per-shape, per-frame factors of the second-difference rows
// (SpacetimeProblem::smoothing_weight).
struct Temporal {
  MatrixXd t0, t1, t2;       // #K×#F
  std::vector<char> has_t2;  // #F: column f of t2 has a non-zero
  Pentadiagonal pattern;     // the one T₀ of every shape when Ω is uniform (empty otherwise)

  Temporal(Eigen::Index F, double s2, double s1, const VectorXd& scale, Eigen::Index K,
           const MatrixXd& omega = MatrixXd()) {
    const VectorXd c = scale.size() ? scale : VectorXd::Ones(K);
    if (omega.size() == 0) {
      // One pentadiagonal pattern for every shape, scaled by c_k (the same arithmetic as
      // building each shape's own, bit for bit).
      VectorXd d0 = VectorXd::Zero(F), d1 = VectorXd::Zero(F), d2 = VectorXd::Zero(F);
      add_rows(VectorXd::Constant(F, s2), s1, d0, d1, d2);
      t0 = c * d0.transpose();
      t1 = c * d1.transpose();
      t2 = c * d2.transpose();
      pattern = {d0, d1, d2};
    } else {
      t0.setZero(K, F), t1.setZero(K, F), t2.setZero(K, F);
      VectorXd d0(F), d1(F), d2(F);
      for (Eigen::Index k = 0; k < K; ++k) {
        d0.setZero(), d1.setZero(), d2.setZero();
        add_rows(s2 * omega.row(k).transpose(), s1, d0, d1, d2);
        t0.row(k) = c[k] * d0.transpose();
        t1.row(k) = c[k] * d1.transpose();
        t2.row(k) = c[k] * d2.transpose();
      }
    }
    has_t2.resize(static_cast<size_t>(F));
    for (Eigen::Index f = 0; f < F; ++f)
      has_t2[static_cast<size_t>(f)] = (t2.col(f).array() != 0.0).any();
  }

  // The rows (1, −2, 1) at r−1, r, r+1 with weight s2_rows[r], and (−1, 1) at f−1, f with s1.
  static void add_rows(const VectorXd& s2_rows, double s1, VectorXd& d0, VectorXd& d1,
                       VectorXd& d2) {
    const Eigen::Index F = d0.size();
    for (Eigen::Index r = 1; r + 1 < F; ++r) {
      const double s2 = s2_rows[r];
      d0[r - 1] += s2;
      d0[r] += 4 * s2;
      d0[r + 1] += s2;
      d1[r] -= 2 * s2;
      d1[r + 1] -= 2 * s2;
      d2[r + 1] += s2;
    }
    for (Eigen::Index f = 1; f < F; ++f) {
      d0[f - 1] += s1;
      d0[f] += s1;
      d1[f] -= s1;
    }
  }

  // Out += T applied along time to every row of W (#K×#F).
  void apply_add(const MatrixXd& W, MatrixXd& out) const {
    const Eigen::Index F = W.cols();
    for (Eigen::Index f = 0; f < F; ++f) {
      VectorXd sum = t0.col(f).cwiseProduct(W.col(f));
      if (f >= 1) sum += t1.col(f).cwiseProduct(W.col(f - 1));
      if (f + 1 < F) sum += t1.col(f + 1).cwiseProduct(W.col(f + 1));
      if (f >= 2) sum += t2.col(f).cwiseProduct(W.col(f - 2));
      if (f + 2 < F) sum += t2.col(f + 2).cwiseProduct(W.col(f + 2));
      out.col(f) += sum;
    }
  }
};

// ∇f(W) = H W + W T − G.
MatrixXd gradient(const SpacetimeProblem& p, const Temporal& t, const MatrixXd& W) {
  MatrixXd g = p.H * W;
  t.apply_add(W, g);
  g -= p.G;
  return g;
}

// f(W) from its gradient: ½⟨W, ∇f + G⟩ − ⟨G, W⟩ + c = ½⟨W, ∇f − G⟩ + c.
double objective_from_gradient(const SpacetimeProblem& p, const MatrixXd& W, const MatrixXd& g) {
  return 0.5 * (W.cwiseProduct(g - p.G)).sum() + p.constant;
}

double spacetime_value(const SpacetimeProblem& p, const Temporal& t, const MatrixXd& W) {
  return objective_from_gradient(p, W, gradient(p, t, W));
}

double projected_gradient_norm(const SpacetimeProblem& p, const MatrixXd& W, const MatrixXd& g) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < W.size(); ++i) {
    double c = g.data()[i];
    if (W.data()[i] <= p.lower.data()[i]) c = std::min(c, 0.0);
    if (W.data()[i] >= p.upper.data()[i]) c = std::max(c, 0.0);
    worst = std::max(worst, std::abs(c));
  }
  return worst;
}

// The reduced Newton system A_II d = b on the free variables of every frame, A = I⊗H + T⊗I,
// factored block by block: L_ff (n_f×n_f) and L_f,f−1 (n_f×n_{f−1}) are stored; L_f,f−2 =
// t2 E L_{f−2,f−2}^{−T} (E selects the shapes free in both frames) is formed when needed.
class BandedNewton {
 public:
  BandedNewton(const MatrixXd& H, const Temporal& t) : H_(H), t_(t) {}

  // free[f]: the free shapes of frame f, ascending. Returns false if a block is not positive
  // definite (cannot happen for H ≻ 0; reported rather than trusted).
  bool factor(const std::vector<std::vector<int>>& free) {
    free_ = &free;
    const size_t F = free.size();
    diag_.resize(F);
    sub_.resize(F);
    const Eigen::Index K = H_.rows();
    position_.assign(F * static_cast<size_t>(K), -1);
    for (size_t f = 0; f < F; ++f)
      for (size_t i = 0; i < free[f].size(); ++i)
        position_[f * static_cast<size_t>(K) + static_cast<size_t>(free[f][i])] =
            static_cast<int>(i);
    MatrixXd X_t, Y_t, S;
    for (size_t f = 0; f < F; ++f) {
      const std::vector<int>& ff = free[f];
      const auto n = static_cast<Eigen::Index>(ff.size());
      S.resize(n, n);
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j) S(i, j) = H_(ff[size_t(i)], ff[size_t(j)]);
      for (Eigen::Index i = 0; i < n; ++i) S(i, i) += t_.t0(ff[size_t(i)], Eigen::Index(f));
      // X = L_f,f−2 (as its transpose, q×n).
      const bool has_x = f >= 2 && t_.has_t2[f] && !free[f - 2].empty() && n > 0;
      if (has_x) {
        selection_transpose(f - 2, f, t_.t2, X_t);
        diag_[f - 2].triangularView<Eigen::Lower>().solveInPlace(X_t);
        S.selfadjointView<Eigen::Lower>().rankUpdate(X_t.transpose(), -1.0);
      }
      if (f >= 1 && !free[f - 1].empty() && n > 0) {
        selection_transpose(f - 1, f, t_.t1, Y_t);
        if (has_x && !free[f - 2].empty()) Y_t.noalias() -= sub_[f - 1] * X_t;
        diag_[f - 1].triangularView<Eigen::Lower>().solveInPlace(Y_t);
        S.selfadjointView<Eigen::Lower>().rankUpdate(Y_t.transpose(), -1.0);
        sub_[f] = Y_t.transpose();
      } else {
        sub_[f].resize(n, f >= 1 ? static_cast<Eigen::Index>(free[f - 1].size()) : 0);
        sub_[f].setZero();
      }
      Eigen::LLT<MatrixXd> llt(S);  // reads the lower triangle, all the rank updates write
      if (llt.info() != Eigen::Success) return false;
      diag_[f] = llt.matrixL();
    }
    return true;
  }

  // Solves A_II x = b for b given per frame (#n_f each), in place.
  void solve(std::vector<VectorXd>& b) const {
    const std::vector<std::vector<int>>& free = *free_;
    const size_t F = free.size();
    VectorXd scattered;
    for (size_t f = 0; f < F; ++f) {  // forward: L y = b
      if (b[f].size() == 0) continue;
      if (f >= 2 && t_.has_t2[f] && b[f - 2].size() > 0) {
        // X y_{f−2} = t2 E L_{f−2}^{−T} y_{f−2}
        scattered = diag_[f - 2].transpose().triangularView<Eigen::Upper>().solve(b[f - 2]);
        gather_add(f - 2, f, -1.0, t_.t2.col(Eigen::Index(f)), scattered, b[f]);
      }
      if (f >= 1 && b[f - 1].size() > 0) b[f].noalias() -= sub_[f] * b[f - 1];
      diag_[f].triangularView<Eigen::Lower>().solveInPlace(b[f]);
    }
    for (size_t f = F; f-- > 0;) {  // backward: Lᵀ x = y
      if (b[f].size() == 0) continue;
      if (f + 1 < F && b[f + 1].size() > 0) b[f].noalias() -= sub_[f + 1].transpose() * b[f + 1];
      if (f + 2 < F && t_.has_t2[f + 2] && b[f + 2].size() > 0) {
        // X_{f+2}ᵀ x_{f+2} = L_f^{−1} t2 Eᵀ x_{f+2}
        scattered.setZero(b[f].size());
        gather_add(f + 2, f, 1.0, t_.t2.col(Eigen::Index(f + 2)), b[f + 2], scattered);
        diag_[f].triangularView<Eigen::Lower>().solveInPlace(scattered);
        b[f] -= scattered;
      }
      diag_[f].transpose().triangularView<Eigen::Upper>().solveInPlace(b[f]);
    }
  }

 private:
  // out (n_from×n_to) = Eᵀ scaled per shape by the temporal diagonal `coef` at frame `to`, where
  // E(i, j) = 1 when free[to][i] == free[from][j].
  void selection_transpose(size_t from, size_t to, const MatrixXd& coef, MatrixXd& out) const {
    const std::vector<int>& a = (*free_)[from];
    const std::vector<int>& b = (*free_)[to];
    out.setZero(static_cast<Eigen::Index>(a.size()), static_cast<Eigen::Index>(b.size()));
    const size_t K = static_cast<size_t>(H_.rows());
    for (size_t j = 0; j < b.size(); ++j) {
      const int i = position_[from * K + static_cast<size_t>(b[j])];
      if (i >= 0) out(i, static_cast<Eigen::Index>(j)) = coef(b[j], Eigen::Index(to));
    }
  }

  // out (over free[to]) += sign · coef ⊙ (values over free[from]) at the shapes free in both
  // (coef: #K, the temporal diagonal linking the two frames).
  void gather_add(size_t from, size_t to, double sign, const VectorXd& coef, const VectorXd& values,
                  VectorXd& out) const {
    const std::vector<int>& b = (*free_)[to];
    const size_t K = static_cast<size_t>(H_.rows());
    for (size_t j = 0; j < b.size(); ++j) {
      const int i = position_[from * K + static_cast<size_t>(b[j])];
      if (i >= 0) out[static_cast<Eigen::Index>(j)] += sign * coef[b[j]] * values[i];
    }
  }

  const MatrixXd& H_;
  const Temporal& t_;
  const std::vector<std::vector<int>>* free_ = nullptr;
  std::vector<int> position_;   // #F·#K position of shape k in free[f], or −1
  std::vector<MatrixXd> diag_;  // L_ff
  std::vector<MatrixXd> sub_;   // L_f,f−1
};

// The bound a diagonally scaled gradient step w − g/A_kk from W(k, f) reaches: −1 the lower
// (and every held weight, lower = upper), +1 the upper, 0 neither (free).
int predicted_bound(const SpacetimeProblem& p, const Temporal& t, const MatrixXd& W,
                    const MatrixXd& g, Eigen::Index k, Eigen::Index f) {
  const double lo = p.lower(k, f), hi = p.upper(k, f);
  const double y = W(k, f) - g(k, f) / (p.H(k, k) + t.t0(k, f));
  if (lo == hi || y <= lo) return -1;
  return y >= hi ? 1 : 0;
}

// Primal-dual active set steps (Hintermüller, Ito & Kunisch 2003): the bound set predicted by
// one diagonally scaled gradient step, x − g / A_ii, then the exact minimiser on that face. From
// the per-frame solution this usually settles in a few steps; it is not monotone and can cycle
// (at 10⁴ frames it did, through ~30 variables), so it stops once a step changes no fewer
// statuses than the fewest before, and the projected Newton method takes over from the best
// feasible point it saw (and finishes at once when the set was right). W (#K×#F, feasible) and g =
// ∇f(W) are updated in place; returns the steps taken.
int primal_dual_active_set(const SpacetimeProblem& p, const Temporal& t, BandedNewton& newton,
                           int max_steps, MatrixXd& W, MatrixXd& g) {
  const Eigen::Index K = p.H.rows(), F = p.G.cols();
  std::vector<signed char> status(static_cast<size_t>(K * F), 2), previous;
  std::vector<std::vector<int>> free(static_cast<size_t>(F));
  std::vector<VectorXd> step(static_cast<size_t>(F));
  MatrixXd best = W, X = W;
  double best_value = objective_from_gradient(p, W, g);
  size_t fewest_changes = status.size() + 1;
  int steps = 0;
  for (; steps < max_steps; ++steps) {
    previous = status;
    for (Eigen::Index f = 0; f < F; ++f) {
      std::vector<int>& ff = free[static_cast<size_t>(f)];
      ff.clear();
      for (Eigen::Index k = 0; k < K; ++k) {
        signed char& st = status[static_cast<size_t>(f * K + k)];
        st = static_cast<signed char>(predicted_bound(p, t, X, g, k, f));
        if (st < 0) {
          X(k, f) = p.lower(k, f);
        } else if (st > 0) {
          X(k, f) = p.upper(k, f);
        } else {
          ff.push_back(static_cast<int>(k));
        }
      }
    }
    if (steps > 0) {
      // The face repeats: X is its minimiser. Or PDAS stopped converging (it can cycle): the
      // projected Newton method takes over.
      const size_t changes = static_cast<size_t>(
          std::inner_product(status.begin(), status.end(), previous.begin(), std::ptrdiff_t(0),
                             std::plus<>(), std::not_equal_to<>()));
      if (changes == 0 || changes >= fewest_changes) break;
      fewest_changes = changes;
    }
    g = gradient(p, t, X);
    for (Eigen::Index f = 0; f < F; ++f) {
      const std::vector<int>& ff = free[static_cast<size_t>(f)];
      VectorXd& b = step[static_cast<size_t>(f)];
      b.resize(static_cast<Eigen::Index>(ff.size()));
      for (size_t i = 0; i < ff.size(); ++i) b[Eigen::Index(i)] = -g(ff[i], f);
    }
    if (!newton.factor(free)) break;
    newton.solve(step);
    for (Eigen::Index f = 0; f < F; ++f) {
      const std::vector<int>& ff = free[static_cast<size_t>(f)];
      for (size_t i = 0; i < ff.size(); ++i)
        X(ff[i], f) += step[static_cast<size_t>(f)][Eigen::Index(i)];
    }
    g = gradient(p, t, X);
    const MatrixXd feasible = X.cwiseMax(p.lower).cwiseMin(p.upper);
    const double value = spacetime_value(p, t, feasible);
    if (value < best_value) best_value = value, best = feasible;
  }
  W = best;
  g = gradient(p, t, W);
  return steps;
}

// The projected Newton direction D (#K×#F) at the feasible W with gradient g. The bound set is
// the one the primal-dual active set steps predict (a diagonally scaled gradient step w − g/A_ii
// that reaches a bound moves the variable onto it), and the free variables take the Newton step
// of the reduced problem with the bound ones already moved (−(g + A·D) on the free set), so the
// full step is the minimiser on that face. A free variable on its bound whose step points out of
// the box is bound too and the step recomputed (the projection arc would only clip it). Before,
// Bertsekas's ε-binding set (1982) with a free step that ignored the bound moves stalled at 10⁴
// frames: the inconsistent step held the Armijo search at 2⁻⁷ for a hundred steps (KKT 7e-5).
// free and step are workspaces. Returns false if a factorisation fails.
bool newton_direction(const SpacetimeProblem& p, const Temporal& t, BandedNewton& newton,
                      const MatrixXd& W, const MatrixXd& g, std::vector<std::vector<int>>& free,
                      std::vector<VectorXd>& step, MatrixXd& D) {
  const Eigen::Index K = p.H.rows(), F = p.G.cols();
  std::vector<char> pinned(static_cast<size_t>(K * F), 0);
  for (bool repinned = true; repinned;) {
    D.setZero();
    for (Eigen::Index f = 0; f < F; ++f) {
      std::vector<int>& ff = free[static_cast<size_t>(f)];
      ff.clear();
      for (Eigen::Index k = 0; k < K; ++k) {
        const double w = W(k, f), lo = p.lower(k, f), hi = p.upper(k, f);
        if (lo == hi || pinned[static_cast<size_t>(f * K + k)]) continue;
        const int bound = predicted_bound(p, t, W, g, k, f);
        if (bound < 0) {
          D(k, f) = lo - w;
        } else if (bound > 0) {
          D(k, f) = hi - w;
        } else {
          ff.push_back(static_cast<int>(k));
        }
      }
    }
    // The free variables' step sees the binding ones on their bounds: g + A·D on the free set.
    MatrixXd moved_gradient = g + p.H * D;
    t.apply_add(D, moved_gradient);
    for (Eigen::Index f = 0; f < F; ++f) {
      const std::vector<int>& ff = free[static_cast<size_t>(f)];
      VectorXd& b = step[static_cast<size_t>(f)];
      b.resize(static_cast<Eigen::Index>(ff.size()));
      for (size_t i = 0; i < ff.size(); ++i) b[Eigen::Index(i)] = -moved_gradient(ff[i], f);
    }
    if (!newton.factor(free)) return false;
    newton.solve(step);
    repinned = false;
    for (Eigen::Index f = 0; f < F; ++f) {
      const std::vector<int>& ff = free[static_cast<size_t>(f)];
      for (size_t i = 0; i < ff.size(); ++i) {
        const int k = ff[i];
        const double d = step[static_cast<size_t>(f)][Eigen::Index(i)];
        D(k, f) = d;
        if ((W(k, f) <= p.lower(k, f) && d < 0) || (W(k, f) >= p.upper(k, f) && d > 0)) {
          pinned[static_cast<size_t>(f * K + k)] = 1;
          repinned = true;
        }
      }
    }
  }
  return true;
}

void check(const SpacetimeProblem& p, const SpacetimeOptions& o, const MatrixXd* warm) {
  const Eigen::Index K = p.H.rows(), F = p.G.cols();
  auto fail = [](const std::string& what) { throw InputError("spacetime solve: " + what); };
  if (K == 0 || p.H.cols() != K) fail("H must be square and non-empty");
  if (p.G.rows() != K)
    fail("G has " + std::to_string(p.G.rows()) + " rows, H is " + std::to_string(K));
  if (p.lower.rows() != K || p.lower.cols() != F || p.upper.rows() != K || p.upper.cols() != F)
    fail("the bounds must be #K×#F like G");
  if (!p.H.allFinite() || !p.G.allFinite() || !p.lower.allFinite() || !p.upper.allFinite())
    fail("non-finite input");
  if ((p.lower.array() > p.upper.array()).any()) fail("a lower bound is above its upper bound");
  if (!(o.second_difference >= 0) || !(o.first_difference >= 0))
    fail("the smoothing weights must be >= 0");
  if (warm && (warm->rows() != K || warm->cols() != F)) fail("the warm start must be #K×#F");
  if (p.smoothing_scale.size() != 0 &&
      (p.smoothing_scale.size() != K || !(p.smoothing_scale.array() >= 0).all()))
    fail("smoothing_scale must be empty or #K factors >= 0");
  if (p.smoothing_weight.size() != 0 &&
      (p.smoothing_weight.rows() != K || p.smoothing_weight.cols() != F ||
       !(p.smoothing_weight.array() >= 0).all() || !p.smoothing_weight.allFinite()))
    fail("smoothing_weight must be empty or #K×#F finite factors >= 0");
}

}  // namespace

double spacetime_objective(const SpacetimeProblem& p, const SpacetimeOptions& o,
                           const MatrixXd& W) {
  const Temporal t(p.G.cols(), o.second_difference, o.first_difference, p.smoothing_scale,
                   p.H.rows(), p.smoothing_weight);
  return objective_from_gradient(p, W, gradient(p, t, W));
}

SpacetimeResult solve_spacetime_lsq(const SpacetimeProblem& p, const SpacetimeOptions& o,
                                    const MatrixXd* warm) {
  check(p, o, warm);
  const Eigen::Index K = p.H.rows(), F = p.G.cols();
  const Temporal t(F, o.second_difference, o.first_difference, p.smoothing_scale, K,
                   p.smoothing_weight);
  SpacetimeResult r;
  r.W = warm ? *warm : MatrixXd::Zero(K, F);
  r.W = r.W.cwiseMax(p.lower).cwiseMin(p.upper);
  const VectorXd c = p.smoothing_scale.size() ? p.smoothing_scale : VectorXd::Ones(K);
  if (o.admm && t.pattern.main.size() == F && (c.array() > 0).all() &&
      (o.second_difference > 0 || o.first_difference > 0)) {
    SpacetimeAdmmOptions ao;
    ao.tolerance = o.admm_tolerance;
    // At most about one exact step's work: a step factors ~4·K³ flops per frame, an ADMM
    // iteration costs ~4·K² (two #K×#K products), so K iterations. Past that ADMM's linear tail
    // costs more than the exact steps it would save (180-frame shots took 100–300 iterations to
    // its tolerance, 2.4× the exact path's time; the 10⁴-frame bench needs 28).
    ao.max_iterations = std::min<int>(o.max_admm_iterations, static_cast<int>(K));
    SpacetimeAdmmResult admm =
        solve_spacetime_admm(p.H, c, t.pattern, p.G, p.lower, p.upper, r.W, ao);
    r.W.swap(admm.W);
    r.admm_iterations = admm.iterations;
  }
  const double scale = std::max(p.G.lpNorm<Eigen::Infinity>(), std::numeric_limits<double>::min());
  BandedNewton newton(p.H, t);
  std::vector<std::vector<int>> free(static_cast<size_t>(F));
  std::vector<VectorXd> step(static_cast<size_t>(F));
  MatrixXd g = gradient(p, t, r.W);
  r.iterations = primal_dual_active_set(p, t, newton, o.max_pdas_iterations, r.W, g);
  double f_value = objective_from_gradient(p, r.W, g);
  MatrixXd D(K, F), trial(K, F), g_trial;
  for (;; ++r.iterations) {
    const double pg = projected_gradient_norm(p, r.W, g);
    r.kkt_residual = pg / scale;
    if (r.kkt_residual <= o.tolerance) {
      r.converged = true;
      break;
    }
    if (r.iterations >= o.max_iterations) break;
    if (!newton_direction(p, t, newton, r.W, g, free, step, D))
      throw InputError("spacetime solve: the Hessian is not positive definite");
    // Armijo along the projection arc: sufficient decrease against the first-order prediction
    // gᵀ(W(α) − W) of the projected step.
    double alpha = 1.0;
    bool accepted = false;
    for (int halving = 0; halving < 40; ++halving, alpha *= 0.5) {
      trial = (r.W + alpha * D).cwiseMax(p.lower).cwiseMin(p.upper);
      const double predicted = g.cwiseProduct(trial - r.W).sum();
      if (!(predicted < 0.0)) break;  // no descent left at this precision
      g_trial = gradient(p, t, trial);
      const double f_trial = objective_from_gradient(p, trial, g_trial);
      // Near the optimum the decrease drowns in rounding: a full step that lowers the KKT
      // residual is taken too.
      if (f_trial <= f_value + 1e-4 * predicted ||
          (halving == 0 && projected_gradient_norm(p, trial, g_trial) < 0.5 * pg)) {
        accepted = true;
        r.W.swap(trial);
        g.swap(g_trial);
        f_value = f_trial;
        break;
      }
    }
    if (!accepted) break;  // no decrease left at this precision
  }
  r.objective = f_value;
  return r;
}

SpacetimeResult solve_spacetime_causal(const SpacetimeProblem& p, const SpacetimeOptions& o,
                                       int lookahead) {
  check(p, o, nullptr);
  if (lookahead < 0) throw InputError("spacetime solve: the lookahead must be >= 0");
  const Eigen::Index K = p.H.rows(), F = p.G.cols();
  SpacetimeResult out;
  out.W.resize(K, F);
  out.converged = true;
  MatrixXd warm;
  // A window is a few frames, warm-started from the output: the exact steps alone.
  SpacetimeOptions window_options = o;
  window_options.admm = false;
  for (Eigen::Index t = 0; t < F; ++t) {
    const Eigen::Index first = std::max<Eigen::Index>(0, t - 2);
    const Eigen::Index last = std::min<Eigen::Index>(F - 1, t + lookahead);
    const Eigen::Index n = last - first + 1;
    SpacetimeProblem window;
    window.H = p.H;
    window.smoothing_scale = p.smoothing_scale;
    if (p.smoothing_weight.size())
      window.smoothing_weight = p.smoothing_weight.middleCols(first, n);
    window.G = p.G.middleCols(first, n);
    window.lower = p.lower.middleCols(first, n);
    window.upper = p.upper.middleCols(first, n);
    for (Eigen::Index f = first; f < t; ++f)  // the past is what was output
      window.lower.col(f - first) = window.upper.col(f - first) = out.W.col(f);
    warm = MatrixXd::Zero(K, n);
    for (Eigen::Index f = first; f <= last; ++f)
      warm.col(f - first) = f < t ? out.W.col(f) : (t > 0 ? out.W.col(t - 1) : warm.col(0));
    const SpacetimeResult r = solve_spacetime_lsq(window, window_options, &warm);
    out.W.col(t) = r.W.col(t - first);
    out.kkt_residual = std::max(out.kkt_residual, r.kkt_residual);
    out.iterations += r.iterations;
    out.converged = out.converged && r.converged;
  }
  out.objective = spacetime_objective(p, o, out.W);
  return out;
}

}  // namespace fg
