#include "core/bounded_lsq.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace fg {

// Status of a variable in the active set.
enum : signed char { kAtLower = -1, kFree = 0, kAtUpper = 1 };

// Vectors a solve works in, kept with the state so that a warm frame allocates nothing. They are
// not part of the state: a copy starts with its own, empty.
struct Workspace {
  Eigen::VectorXd g, previous, target, rhs, column, x, bound_part, gradient, z, Hw;
  std::vector<char> taboo;
  Workspace() = default;
  Workspace(const Workspace&) {}
  Workspace& operator=(const Workspace&) { return *this; }
};

struct BoundedLsqState::Impl {
  Eigen::VectorXd w;                  // #K current weights
  std::vector<signed char> status;    // #K kAtLower / kFree / kAtUpper
  std::vector<int> free;              // #F free variables, in the factor's row order
  Eigen::MatrixXd L;                  // #K×#K storage; top-left #F×#F: H_FF = L Lᵀ
  bool factor_with_temporal = false;  // which Gram matrix L factors
  bool factor_valid = true;           // false: rebuild L for `free` before use
  int updates = 0;                    // row appends / deletions since L was built
  Workspace work;
};

BoundedLsqState::BoundedLsqState() = default;
BoundedLsqState::~BoundedLsqState() = default;
BoundedLsqState::BoundedLsqState(const BoundedLsqState& other)
    : impl_(other.impl_ ? std::make_unique<Impl>(*other.impl_) : nullptr) {}
BoundedLsqState& BoundedLsqState::operator=(const BoundedLsqState& other) {
  if (this == &other) return *this;
  if (!other.impl_) {
    impl_.reset();
  } else if (impl_ && impl_->L.rows() == other.impl_->L.rows()) {
    // Into the storage already held, and of L only the free block's lower triangle (the
    // exclusive search copies a state per relaxation; all of L is #K² doubles).
    Impl& to = *impl_;
    const Impl& from = *other.impl_;
    to.w = from.w;
    to.status = from.status;
    to.free = from.free;
    const Eigen::Index n = static_cast<Eigen::Index>(from.free.size());
    for (Eigen::Index j = 0; j < n; ++j)
      to.L.col(j).segment(j, n - j) = from.L.col(j).segment(j, n - j);
    to.factor_with_temporal = from.factor_with_temporal;
    to.factor_valid = from.factor_valid;
    to.updates = from.updates;
  } else {
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}
BoundedLsqState::BoundedLsqState(BoundedLsqState&&) noexcept = default;
BoundedLsqState& BoundedLsqState::operator=(BoundedLsqState&&) noexcept = default;
bool BoundedLsqState::empty() const {
  return impl_ == nullptr;
}
const Eigen::VectorXd& BoundedLsqState::weights() const {
  static const Eigen::VectorXd none;
  return impl_ ? impl_->w : none;
}

namespace {

// Triangular solves with the top-left n×n lower triangle of L (column-major), x in place. A
// substitution is a chain of dependent steps, which latency, not arithmetic, bounds at these
// sizes (n ≤ ~100). So rows go in blocks of kBlock: a short chain inside the block, then the
// block's effect on (or from) the rest as one matrix-vector product, whose independent dot
// products or updates run at full throughput. Multiplying by the reciprocal of a pivot keeps
// the division (known in advance) off the chain.
constexpr int kBlock = 4;

// x ← L⁻¹ x.
void forward_solve(const Eigen::MatrixXd& L, int n, Eigen::VectorXd& x) {
  for (int j0 = 0; j0 < n; j0 += kBlock) {
    const int b = std::min(kBlock, n - j0);
    for (int j = j0; j < j0 + b; ++j) {
      x[j] *= 1.0 / L(j, j);
      for (int i = j + 1; i < j0 + b; ++i) x[i] -= L(i, j) * x[j];
    }
    const int rest = n - j0 - b;
    if (rest > 0)
      x.segment(j0 + b, rest).noalias() -= L.block(j0 + b, j0, rest, b) * x.segment(j0, b);
  }
}

// x ← L⁻ᵀ x.
void backward_solve(const Eigen::MatrixXd& L, int n, Eigen::VectorXd& x) {
  for (int end = n; end > 0; end -= kBlock) {
    const int b = std::min(kBlock, end), i0 = end - b, rest = n - end;
    if (rest > 0)
      x.segment(i0, b).noalias() -= L.block(end, i0, rest, b).transpose() * x.segment(end, rest);
    for (int i = end - 1; i >= i0; --i) {
      for (int j = i + 1; j < end; ++j) x[i] -= L(j, i) * x[j];
      x[i] *= 1.0 / L(i, i);
    }
  }
}

// The active-set iteration for min ½wᵀHw − gᵀw, lo ≤ w ≤ hi, on one state.
class ActiveSet {
 public:
  ActiveSet(const Eigen::MatrixXd& H, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
            double dependency_tolerance, BoundedLsqState::Impl& s)
      : H_(H),
        lo_(lo),
        hi_(hi),
        dependency_tolerance_(dependency_tolerance),
        s_(s),
        rhs_(s.work.rhs),
        column_(s.work.column),
        x_(s.work.x),
        bound_part_(s.work.bound_part),
        gradient_(s.work.gradient),
        z_(s.work.z) {}

  // Builds the free block's factor from scratch for the state's current status (after a change
  // of Gram matrix or a warm start from bare weights). Dependent free variables snap to the
  // nearer bound.
  void refactor() {
    std::vector<int> wanted;
    wanted.swap(s_.free);
    s_.updates = 0;
    for (int k : wanted) {
      if (!append(k, /*force=*/false)) snap_to_nearer_bound(k);
    }
  }

  // Makes the state consistent with other bounds than those of its last solve (a branch of an
  // exclusive group), keeping the factor: each weight is clamped in; a free weight now on a
  // bound leaves the factor (a downdate), a bound one strictly inside joins it (an append).
  void conform() {
    for (Eigen::Index k = 0; k < s_.w.size(); ++k) {
      const signed char before = s_.status[static_cast<size_t>(k)];
      signed char status = kFree;
      if (s_.w[k] <= lo_[k]) {
        s_.w[k] = lo_[k];
        status = kAtLower;
      } else if (s_.w[k] >= hi_[k]) {
        s_.w[k] = hi_[k];
        status = kAtUpper;
      }
      if (before == kFree && status != kFree) remove(position(static_cast<int>(k)), false);
      s_.status[static_cast<size_t>(k)] = status;
      if (before != kFree && status == kFree) {
        s_.status[static_cast<size_t>(k)] = before;  // append() frees it
        if (!append(static_cast<int>(k), /*force=*/false))
          snap_to_nearer_bound(static_cast<int>(k));
      }
    }
  }

  // Runs to a KKT point. Returns the number of active-set changes; `converged` is set when the
  // KKT conditions hold.
  int run(const Eigen::VectorXd& g, int max_iterations, bool& converged) {
    const int K = static_cast<int>(H_.rows());
    const double gradient_tolerance =
        1e-13 * std::max({g.lpNorm<Eigen::Infinity>(),
                          H_.diagonal().maxCoeff() * std::max(lo_.lpNorm<Eigen::Infinity>(),
                                                              hi_.lpNorm<Eigen::Infinity>()),
                          std::numeric_limits<double>::min()});
    std::vector<char>& taboo = s_.work.taboo;
    taboo.assign(static_cast<size_t>(K), 0);
    gradient_.resize(K);
    converged = false;
    int iterations = 0;
    Eigen::VectorXd& target = s_.work.target;
    target.resize(K);
    reset_z(g);
    while (iterations < max_iterations) {
      solve_free(target);
      // Step towards the free subproblem's minimiser, stopped by the first bound it meets.
      double step = 1.0;
      int blocker = -1;
      for (int k : s_.free) {
        const double from = s_.w[k], to = target[k];
        if (to < lo_[k] && to < from) {
          const double t = (lo_[k] - from) / (to - from);
          if (t < step) step = t, blocker = k;
        } else if (to > hi_[k] && to > from) {
          const double t = (hi_[k] - from) / (to - from);
          if (t < step) step = t, blocker = k;
        }
      }
      step = std::max(step, 0.0);
      for (int k : s_.free) s_.w[k] += step * (target[k] - s_.w[k]);
      if (blocker >= 0) {
        ++iterations;
        if (step > 0.0) std::fill(taboo.begin(), taboo.end(), 0);
        bind(blocker, target[blocker] < lo_[blocker] ? kAtLower : kAtUpper);
        // A variable released and blocked again without moving is at the tolerance floor.
        if (step == 0.0) taboo[static_cast<size_t>(blocker)] = 1;
        continue;
      }
      // Subproblem optimum reached: look for the bound variable whose multiplier is wrong. H is
      // symmetric, so row k of Hw is the (contiguous) column k dotted with w.
      int release = -1;
      double worst = gradient_tolerance;
      for (int k = 0; k < K; ++k) {
        const signed char st = s_.status[static_cast<size_t>(k)];
        if (st == kFree || taboo[static_cast<size_t>(k)]) continue;
        gradient_[k] = H_.col(k).dot(s_.w) - g[k];
        const double violation = st == kAtLower ? -gradient_[k] : gradient_[k];
        if (violation > worst) worst = violation, release = k;
      }
      if (release < 0) {
        converged = true;
        break;
      }
      ++iterations;
      if (!append_updating_z(release, g)) {
        push_along_null_direction(release, gradient_[release]);
        reset_z(g);
      }
    }
    return iterations;
  }

 private:
  int num_free() const { return static_cast<int>(s_.free.size()); }

  // z ← L⁻¹ (g_F − H_FB w_B): the forward-solved right-hand side of the free subproblem. Kept up
  // to date through appends and deletions, so that each step costs one backward solve.
  void reset_z(const Eigen::VectorXd& g) {
    const int n = num_free();
    bound_part_.setZero(H_.rows());  // H_:B w_B, column by column (bound weights are often 0)
    for (Eigen::Index b = 0; b < H_.rows(); ++b)
      if (s_.status[static_cast<size_t>(b)] != kFree && s_.w[b] != 0.0)
        bound_part_ += H_.col(b) * s_.w[b];
    z_.resize(H_.rows());
    for (int i = 0; i < n; ++i) {
      const int k = s_.free[static_cast<size_t>(i)];
      z_[i] = g[k] - bound_part_[k];
    }
    forward_solve(s_.L, n, z_);
  }

  // The free subproblem's minimiser w_F = L⁻ᵀ z, written into `target` (free entries only).
  void solve_free(Eigen::VectorXd& target) {
    const int n = num_free();
    if (n == 0) return;
    rhs_ = z_.head(n);
    backward_solve(s_.L, n, rhs_);
    for (int i = 0; i < n; ++i) target[s_.free[static_cast<size_t>(i)]] = rhs_[i];
  }

  // append(k) for a bound variable k leaving its bound, with z extended to the new free set:
  // the old rows gain H_Fk·w_k (k no longer counts as bound), and the new row is
  // (g_k − H_kB w_B − lᵀz) / L_kk.
  bool append_updating_z(int k, const Eigen::VectorXd& g) {
    const double value = s_.w[k];
    if (!append(k, /*force=*/false)) return false;
    const int n = num_free() - 1;  // position of k
    if (value != 0.0) z_.head(n) += value * column_;
    double rhs = g[k];
    for (Eigen::Index b = 0; b < H_.rows(); ++b)
      if (s_.status[static_cast<size_t>(b)] != kFree && s_.w[b] != 0.0) rhs -= H_(b, k) * s_.w[b];
    z_[n] = (rhs - column_.dot(z_.head(n))) / s_.L(n, n);
    return true;
  }

  // Appends variable k to the factor: L ← [L 0; lᵀ √δ] with l = L⁻¹ H_Fk, δ = H_kk − ‖l‖².
  // Returns false (and changes nothing) when k is linearly dependent on the free set, unless
  // `force` and δ > 0.
  bool append(int k, bool force) {
    const int n = num_free();
    column_.resize(n);
    for (int i = 0; i < n; ++i) column_[i] = H_(s_.free[static_cast<size_t>(i)], k);
    forward_solve(s_.L, n, column_);
    const double pivot2 = H_(k, k) - column_.squaredNorm();
    if (!(pivot2 > dependency_tolerance_ * H_(k, k)) && !(force && pivot2 > 0.0)) return false;
    s_.L.row(n).head(n) = column_.transpose();
    s_.L(n, n) = std::sqrt(pivot2);
    s_.free.push_back(k);
    s_.status[static_cast<size_t>(k)] = kFree;
    ++s_.updates;
    return true;
  }

  // Removes free variable k from the factor and fixes it at a bound, z carried along.
  void bind(int k, signed char at) {
    const int n = num_free();
    remove(position(k), /*carry_z=*/true);
    s_.status[static_cast<size_t>(k)] = at;
    s_.w[k] = at == kAtLower ? lo_[k] : hi_[k];
    // k now counts as bound at w_k: the free rows lose H_Fk·w_k.
    if (s_.w[k] != 0.0 && n > 1) {
      column_.resize(n - 1);
      for (int i = 0; i < n - 1; ++i) column_[i] = H_(s_.free[static_cast<size_t>(i)], k);
      forward_solve(s_.L, n - 1, column_);
      z_.head(n - 1) -= s_.w[k] * column_;
    }
  }

  int position(int k) const {
    return static_cast<int>(std::find(s_.free.begin(), s_.free.end(), k) - s_.free.begin());
  }

  // Deletes row/column p of L (and entry p of z when carry_z). That leaves the trailing block
  // needing L₂₂' L₂₂'ᵀ = L₂₂ L₂₂ᵀ + x xᵀ (x = L(p+1:, p)): a rank-one Cholesky update, O(#F²).
  void remove(int p, bool carry_z) {
    const int n = num_free();
    const int m = n - p - 1;
    if (m > 0) {
      x_ = s_.L.col(p).segment(p + 1, m);
      auto L22 = s_.L.block(p + 1, p + 1, m, m);
      // The same rotations carry z: L₂₂ z₂ + x z_p = L₂₂' z₂'.
      double zeta = carry_z ? z_[p] : 0.0;
      for (int i = 0; i < m; ++i) {
        // Entries of a Cholesky factor of a finite Gram matrix: no overflow to guard against.
        const double r = std::sqrt(L22(i, i) * L22(i, i) + x_[i] * x_[i]);
        const double cosine = L22(i, i) / r, sine = x_[i] / r;
        if (carry_z) {
          const double zi = z_[p + 1 + i];
          z_[p + 1 + i] = cosine * zi + sine * zeta;
          zeta = cosine * zeta - sine * zi;
        }
        const double c = r / L22(i, i), sn = x_[i] / L22(i, i), inverse_c = L22(i, i) / r;
        L22(i, i) = r;
        // Multiplying by 1/c: a division per entry would dominate the downdate.
        double* __restrict column = &L22(0, i);
        double* __restrict x = x_.data();
        for (int j = i + 1; j < m; ++j) {
          column[j] = (column[j] + sn * x[j]) * inverse_c;
          x[j] = c * x[j] - sn * column[j];
        }
      }
      // Shift the rows below p up and the columns right of p left, column by column (contiguous).
      for (int j = 0; j < p; ++j) {
        double* column = &s_.L(0, j);
        std::copy(column + p + 1, column + n, column + p);
      }
      for (int j = p; j < n - 1; ++j)
        std::copy(&s_.L(j + 1, j + 1), &s_.L(0, j + 1) + n, &s_.L(j, j));
      if (carry_z)
        for (int i = p; i < n - 1; ++i) z_[i] = z_[i + 1];
    }
    s_.free.erase(s_.free.begin() + p);
    ++s_.updates;
  }

  void snap_to_nearer_bound(int k) {
    const bool lower = s_.w[k] - lo_[k] <= hi_[k] - s_.w[k];
    s_.status[static_cast<size_t>(k)] = lower ? kAtLower : kAtUpper;
    s_.w[k] = lower ? lo_[k] : hi_[k];
  }

  // Variable j violates its multiplier but its column is (numerically) in the span of the free
  // ones: H_{F∪j} is singular along p = (−s·H_FF⁻¹H_Fj, s), where the objective is linear. Move
  // along p (downhill) until a bound blocks; if a free variable blocks, bind it — j is then
  // independent of the rest and joins the factor.
  void push_along_null_direction(int j, double gradient_at_start) {
    const int K = static_cast<int>(H_.rows());
    const double sign = s_.status[static_cast<size_t>(j)] == kAtUpper ? -1.0 : 1.0;
    // Gradient along the direction only changes by δ·t, negligible here; its sign fixes s.
    const double slope = sign * gradient_at_start;
    for (int guard = 0; guard <= K; ++guard) {
      const int n = num_free();
      column_.resize(n);
      for (int i = 0; i < n; ++i) column_[i] = H_(s_.free[static_cast<size_t>(i)], j);
      forward_solve(s_.L, n, column_);
      const double pivot2 = H_(j, j) - column_.squaredNorm();
      if (pivot2 > dependency_tolerance_ * H_(j, j)) {
        append(j, false);
        return;
      }
      backward_solve(s_.L, n, column_);  // u = H_FF⁻¹ H_Fj
      // Largest step: j to its other bound, or a free variable to one of its bounds.
      double t = sign > 0 ? hi_[j] - s_.w[j] : s_.w[j] - lo_[j];
      int blocker = j;
      for (int i = 0; i < n; ++i) {
        const int k = s_.free[static_cast<size_t>(i)];
        const double p = -sign * column_[i];
        if (p > 0.0 && (hi_[k] - s_.w[k]) < t * p) t = (hi_[k] - s_.w[k]) / p, blocker = k;
        if (p < 0.0 && (lo_[k] - s_.w[k]) > t * p) t = (lo_[k] - s_.w[k]) / p, blocker = k;
      }
      // With a tiny positive pivot the objective has a minimum along p; stop there if closer.
      if (pivot2 > 0.0 && slope < 0.0 && -slope / pivot2 < t) {
        const double t_min = -slope / pivot2;
        for (int i = 0; i < n; ++i)
          s_.w[s_.free[static_cast<size_t>(i)]] -= t_min * sign * column_[i];
        s_.w[j] += t_min * sign;
        append(j, /*force=*/true);
        return;
      }
      t = std::max(t, 0.0);
      for (int i = 0; i < n; ++i) s_.w[s_.free[static_cast<size_t>(i)]] -= t * sign * column_[i];
      s_.w[j] = std::clamp(s_.w[j] + t * sign, lo_[j], hi_[j]);
      if (blocker == j) {
        s_.status[static_cast<size_t>(j)] = sign > 0 ? kAtUpper : kAtLower;
        s_.w[j] = sign > 0 ? hi_[j] : lo_[j];
        return;
      }
      const double p =
          -sign * column_[static_cast<size_t>(std::find(s_.free.begin(), s_.free.end(), blocker) -
                                              s_.free.begin())];
      bind(blocker, p > 0.0 ? kAtUpper : kAtLower);
    }
    // Unreachable in exact arithmetic (each pass binds one free variable); leave j on a bound.
    snap_to_nearer_bound(j);
  }

  const Eigen::MatrixXd& H_;
  const Eigen::VectorXd& lo_;
  const Eigen::VectorXd& hi_;
  double dependency_tolerance_;
  BoundedLsqState::Impl& s_;
  Eigen::VectorXd &rhs_, &column_, &x_, &bound_part_, &gradient_, &z_;  // s_.work's
};

void require_size(const Eigen::VectorXd* v, Eigen::Index n, const char* what) {
  if (v == nullptr) return;
  if (v->size() != n) {
    throw InputError(std::string("BoundedLsqSolver: ") + what + " has " +
                     std::to_string(v->size()) + " entries, expected " + std::to_string(n));
  }
  if (!v->allFinite())
    throw InputError(std::string("BoundedLsqSolver: ") + what + " has a non-finite entry");
}

void require_nonnegative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    std::ostringstream msg;
    msg << "BoundedLsqSolver: " << name << " must be finite and >= 0, got " << value;
    throw InputError(msg.str());
  }
}

// Makes a warm state consistent with other bounds than those of its last solve (a branch of an
// exclusive group): each weight is clamped in, a weight on a bound is bound there, one strictly
// inside is free. The factor is rebuilt when the free set changes.
void conform_to_bounds(BoundedLsqState::Impl& s, const Eigen::VectorXd& lo,
                       const Eigen::VectorXd& hi) {
  bool changed = false;
  for (Eigen::Index k = 0; k < s.w.size(); ++k) {
    const auto i = static_cast<size_t>(k);
    signed char status = kFree;
    if (s.w[k] <= lo[k]) {
      s.w[k] = lo[k];
      status = kAtLower;
    } else if (s.w[k] >= hi[k]) {
      s.w[k] = hi[k];
      status = kAtUpper;
    }
    if ((status == kFree) != (s.status[i] == kFree)) changed = true;
    s.status[i] = status;
  }
  if (!changed) return;
  std::vector<int> free;
  for (int k : s.free)
    if (s.status[static_cast<size_t>(k)] == kFree) free.push_back(k);
  for (Eigen::Index k = 0; k < s.w.size(); ++k)
    if (s.status[static_cast<size_t>(k)] == kFree &&
        std::find(free.begin(), free.end(), static_cast<int>(k)) == free.end())
      free.push_back(static_cast<int>(k));
  s.free = std::move(free);
  s.factor_valid = false;
}

}  // namespace

BoundedLsqSolver::BoundedLsqSolver(const Eigen::MatrixXd& B, BoundedLsqOptions options)
    : B_(B), options_(std::move(options)) {
  const Eigen::Index K = B_.cols();
  if (B_.rows() == 0 || K == 0) {
    throw InputError("BoundedLsqSolver: the matrix is empty (" + std::to_string(B_.rows()) + "×" +
                     std::to_string(K) + ")");
  }
  if (!B_.allFinite()) throw InputError("BoundedLsqSolver: the matrix has a non-finite entry");
  require_nonnegative(options_.l2, "l2 (λ)");
  require_nonnegative(options_.temporal, "temporal (μ)");
  require_nonnegative(options_.l1, "l1 (α)");
  lo_ = options_.lower_bounds.size() ? options_.lower_bounds
                                     : Eigen::VectorXd::Constant(K, options_.lower);
  hi_ = options_.upper_bounds.size() ? options_.upper_bounds
                                     : Eigen::VectorXd::Constant(K, options_.upper);
  if (lo_.size() != K || hi_.size() != K) {
    throw InputError("BoundedLsqSolver: " + std::to_string(lo_.size()) + " lower and " +
                     std::to_string(hi_.size()) + " upper bounds for " + std::to_string(K) +
                     " variables");
  }
  for (Eigen::Index k = 0; k < K; ++k) {
    if (!std::isfinite(lo_[k]) || !std::isfinite(hi_[k]) || lo_[k] > hi_[k]) {
      std::ostringstream msg;
      msg << "BoundedLsqSolver: variable " << k << " has bounds [" << lo_[k] << ", " << hi_[k]
          << "]; bounds must be finite with lower <= upper";
      throw InputError(msg.str());
    }
    if (options_.l1 > 0.0 && lo_[k] < 0.0) {
      throw InputError("BoundedLsqSolver: the l1 term needs lower bounds >= 0 (variable " +
                       std::to_string(k) + " has a negative lower bound)");
    }
  }
  H_no_temporal_ = B_.transpose() * B_;
  H_no_temporal_.diagonal().array() += options_.l2;
  H_ = H_no_temporal_;
  H_.diagonal().array() += options_.temporal;
  for (Eigen::Index k = 0; k < K; ++k) {
    if (!(H_(k, k) > 0.0) && options_.l1 == 0.0) {
      throw InputError("BoundedLsqSolver: column " + std::to_string(k) +
                       " is zero, so its weight is undetermined; use l2 > 0 or drop the shape");
    }
  }
  if (options_.max_iterations <= 0) options_.max_iterations = 10 * static_cast<int>(K) + 50;
  inverse_diagonal_.setConstant(K, std::numeric_limits<double>::infinity());
  const Eigen::LLT<Eigen::MatrixXd> llt(H_no_temporal_);
  // Past a condition of 10¹⁰ the inverse's diagonal is not trusted (its error grows with it).
  if (llt.info() == Eigen::Success && llt.rcond() > 1e-10) {
    Eigen::MatrixXd inverse = llt.solve(Eigen::MatrixXd::Identity(K, K));
    const Eigen::VectorXd d = inverse.diagonal();
    for (Eigen::Index k = 0; k < K; ++k)
      if (std::isfinite(d[k]) && d[k] > 0.0) inverse_diagonal_[k] = d[k];
    if (inverse.allFinite() && (d.array() > 0.0).all()) inverse_ = std::move(inverse);
  }
}

BoundedLsqResult BoundedLsqSolver::run(const Eigen::VectorXd& bt_d, double d_squared_norm,
                                       BoundedLsqState& state, const Eigen::VectorXd* prior,
                                       const Eigen::VectorXd* previous,
                                       const Eigen::VectorXd* lower,
                                       const Eigen::VectorXd* upper) const {
  const Eigen::Index K = num_variables();
  const Eigen::VectorXd& lo_ = lower ? *lower : this->lo_;
  const Eigen::VectorXd& hi_ = upper ? *upper : this->hi_;
  const bool temporal = options_.temporal > 0.0 && previous != nullptr;
  const Eigen::MatrixXd& H = temporal ? H_ : H_no_temporal_;

  if (!state.impl_) state.impl_ = std::make_unique<BoundedLsqState::Impl>();
  BoundedLsqState::Impl& s = *state.impl_;
  // Linear term: f(w) = ½wᵀHw − gᵀw + constant.
  Eigen::VectorXd& g = s.work.g;
  g = bt_d;
  double constant = 0.5 * d_squared_norm;
  if (prior != nullptr && options_.l2 > 0.0) {
    g += options_.l2 * *prior;
    constant += 0.5 * options_.l2 * prior->squaredNorm();
  }
  if (temporal) {
    g += options_.temporal * *previous;
    constant += 0.5 * options_.temporal * previous->squaredNorm();
  }
  if (options_.l1 > 0.0) g.array() -= options_.l1;

  const bool fresh = s.w.size() != K;
  if (fresh) {
    s.w = lo_;
    s.status.assign(static_cast<size_t>(K), kAtLower);
    s.free.clear();
  }
  if (s.L.rows() != K) s.L.setZero(K, K);
  ActiveSet active(H, lo_, hi_, options_.dependency_tolerance, s);
  // Rank-one updates are stable, but a factor carried over thousands of frames is rebuilt now and
  // then so that rounding cannot accumulate.
  const bool rebuild = !s.factor_valid || s.factor_with_temporal != temporal || s.updates > 20 * K;
  if (lower || upper) {
    if (rebuild) {
      conform_to_bounds(s, lo_, hi_);
    } else {
      active.conform();
    }
  }
  if (rebuild) active.refactor();
  s.factor_valid = true;
  s.factor_with_temporal = temporal;

  BoundedLsqResult result;
  result.iterations = active.run(g, options_.max_iterations, result.converged);
  result.w = s.w;
  Eigen::VectorXd& Hw = s.work.Hw;
  Hw.noalias() = H * s.w;
  double pg = 0.0;
  for (Eigen::Index k = 0; k < K; ++k) {
    double component = Hw[k] - g[k];
    if (s.w[k] <= lo_[k]) component = std::min(component, 0.0);
    if (s.w[k] >= hi_[k]) component = std::max(component, 0.0);
    pg = std::max(pg, std::abs(component));
  }
  result.projected_gradient = pg;
  result.objective = 0.5 * s.w.dot(Hw) - g.dot(s.w) + constant;
  return result;
}

BoundedLsqResult BoundedLsqSolver::solve(const Eigen::VectorXd& d, const Eigen::VectorXd* warm,
                                         const Eigen::VectorXd* prior,
                                         const Eigen::VectorXd* previous) const {
  const Eigen::Index K = num_variables();
  require_size(&d, num_rows(), "d");
  require_size(warm, K, "warm start");
  require_size(prior, K, "prior");
  require_size(previous, K, "previous frame");
  BoundedLsqState state;
  if (warm != nullptr) {
    state.impl_ = std::make_unique<BoundedLsqState::Impl>();
    BoundedLsqState::Impl& s = *state.impl_;
    s.w = warm->cwiseMax(lo_).cwiseMin(hi_);
    s.status.assign(static_cast<size_t>(K), kFree);
    s.L.setZero(K, K);
    for (Eigen::Index k = 0; k < K; ++k) {
      if (s.w[k] <= lo_[k]) {
        s.status[static_cast<size_t>(k)] = kAtLower;
      } else if (s.w[k] >= hi_[k]) {
        s.status[static_cast<size_t>(k)] = kAtUpper;
      } else {
        s.free.push_back(static_cast<int>(k));
      }
    }
    s.factor_valid = false;  // run() factors the free set
  }
  BoundedLsqResult result =
      run(B_.transpose() * d, d.squaredNorm(), state, prior, previous, nullptr, nullptr);
  result.objective = objective(result.w, d, prior, previous);
  return result;
}

BoundedLsqResult BoundedLsqSolver::solve(const Eigen::VectorXd& d, BoundedLsqState& state,
                                         const Eigen::VectorXd* prior) const {
  require_size(&d, num_rows(), "d");
  BoundedLsqResult result = solve_projected(B_.transpose() * d, d.squaredNorm(), state, prior);
  return result;
}

BoundedLsqResult BoundedLsqSolver::solve_projected(const Eigen::VectorXd& bt_d,
                                                   double d_squared_norm, BoundedLsqState& state,
                                                   const Eigen::VectorXd* prior) const {
  return solve_projected_within(bt_d, d_squared_norm, state, prior, nullptr, nullptr);
}

BoundedLsqResult BoundedLsqSolver::solve_projected_within(const Eigen::VectorXd& bt_d,
                                                          double d_squared_norm,
                                                          BoundedLsqState& state,
                                                          const Eigen::VectorXd* prior,
                                                          const Eigen::VectorXd* lower,
                                                          const Eigen::VectorXd* upper) const {
  const Eigen::Index K = num_variables();
  require_size(&bt_d, K, "Bᵀd");
  require_size(prior, K, "prior");
  if (state.impl_ && state.impl_->w.size() != K) {
    throw InputError("BoundedLsqSolver: the warm-start state holds " +
                     std::to_string(state.impl_->w.size()) + " weights, expected " +
                     std::to_string(K));
  }
  const bool has_previous = !state.empty() && options_.temporal > 0.0;
  // A copy: the solve moves the state's weights.
  if (has_previous) state.impl_->work.previous = state.impl_->w;
  const Eigen::VectorXd* previous = has_previous ? &state.impl_->work.previous : nullptr;
  if (lower || upper) {
    require_size(lower, K, "lower bounds");
    require_size(upper, K, "upper bounds");
    const Eigen::VectorXd& lo = lower ? *lower : lo_;
    const Eigen::VectorXd& hi = upper ? *upper : hi_;
    for (Eigen::Index k = 0; k < K; ++k)
      if (lo[k] > hi[k] || (options_.l1 > 0.0 && lo[k] < 0.0))
        throw InputError("BoundedLsqSolver: variable " + std::to_string(k) +
                         " has per-solve bounds with lower > upper (or a negative lower bound "
                         "with the l1 term)");
  }
  return run(bt_d, d_squared_norm, state, prior, previous, lower, upper);
}

double BoundedLsqSolver::objective(const Eigen::VectorXd& w, const Eigen::VectorXd& d,
                                   const Eigen::VectorXd* prior,
                                   const Eigen::VectorXd* previous) const {
  double value = 0.5 * (B_ * w - d).squaredNorm();
  if (options_.l2 > 0.0) {
    value += 0.5 * options_.l2 * (prior ? (w - *prior).squaredNorm() : w.squaredNorm());
  }
  if (options_.temporal > 0.0 && previous != nullptr)
    value += 0.5 * options_.temporal * (w - *previous).squaredNorm();
  if (options_.l1 > 0.0) value += options_.l1 * w.sum();
  return value;
}

BoundedLsqBatchResult solve_bounded_lsq_batch(const BoundedLsqSolver& solver,
                                              const Eigen::MatrixXd& D,
                                              const BoundedLsqBatchOptions& options) {
  const Eigen::Index F = D.cols();
  const Eigen::Index K = solver.num_variables();
  if (D.rows() != solver.num_rows()) {
    throw InputError("solve_bounded_lsq_batch: frames have " + std::to_string(D.rows()) +
                     " rows, the matrix has " + std::to_string(solver.num_rows()));
  }
  if (!D.allFinite()) throw InputError("solve_bounded_lsq_batch: a frame has a non-finite entry");
  if (options.priors != nullptr && (options.priors->rows() != K || options.priors->cols() != F)) {
    throw InputError("solve_bounded_lsq_batch: priors are " +
                     std::to_string(options.priors->rows()) + "×" +
                     std::to_string(options.priors->cols()) + ", expected " + std::to_string(K) +
                     "×" + std::to_string(F));
  }
  if (options.chunk_frames <= 0) {
    throw InputError("solve_bounded_lsq_batch: chunk_frames must be > 0, got " +
                     std::to_string(options.chunk_frames));
  }
  BoundedLsqBatchResult out;
  // One contiguous column per frame while solving (a row of the #F×#K result is strided across
  // #K pages); transposed once at the end.
  Eigen::MatrixXd frame_weights(K, F);
  out.objective.resize(F);
  out.iterations.resize(F);
  // A temporal term chains every frame to the one before: one causal sequence.
  const Eigen::Index chunk =
      solver.options().temporal > 0.0 ? std::max<Eigen::Index>(F, 1) : options.chunk_frames;
  const Eigen::Index chunks = (F + chunk - 1) / chunk;
  std::vector<int> unconverged(static_cast<size_t>(chunks), 0);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, chunks, 1), [&](const auto& range) {
    for (Eigen::Index c = range.begin(); c != range.end(); ++c) {
      const Eigen::Index first = c * chunk;
      const Eigen::Index n = std::min(chunk, F - first);
      const Eigen::MatrixXd BtD = solver.matrix().transpose() * D.middleCols(first, n);
      BoundedLsqState state;
      Eigen::VectorXd prior;
      for (Eigen::Index f = 0; f < n; ++f) {
        if (options.priors != nullptr) prior = options.priors->col(first + f);
        const BoundedLsqResult r =
            solver.solve_projected(BtD.col(f), D.col(first + f).squaredNorm(), state,
                                   options.priors != nullptr ? &prior : nullptr);
        frame_weights.col(first + f) = r.w;
        out.objective[first + f] = r.objective;
        out.iterations[first + f] = r.iterations;
        if (!r.converged) ++unconverged[static_cast<size_t>(c)];
      }
    }
  });
  out.W = frame_weights.transpose();
  for (int u : unconverged) out.unconverged_frames += u;
  return out;
}

}  // namespace fg
