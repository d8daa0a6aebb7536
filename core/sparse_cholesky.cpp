#include "core/sparse_cholesky.hpp"

#include <cholmod.h>

#include <string>

#include "core/error.hpp"

namespace fg {

namespace {
// Errors come back as status and exceptions, never on stdout.
void start_quietly(cholmod_common& common) {
  cholmod_start(&common);
  common.print = 0;
  common.error_handler = nullptr;
}
}  // namespace

struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;

  Impl() { start_quietly(common); }
  ~Impl() {
    release();
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  void release() {
    if (factor) cholmod_free_factor(&factor, &common);
  }
};

namespace {

// A view of Eigen's compressed column storage as a CHOLMOD matrix (no copy); stype −1: the lower
// triangle stands for the symmetric matrix.
cholmod_sparse view_lower(const Eigen::SparseMatrix<double>& A) {
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.x = const_cast<double*>(A.valuePtr());
  s.stype = -1;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

cholmod_dense view_dense(const Eigen::MatrixXd& B) {
  cholmod_dense d{};
  d.nrow = static_cast<size_t>(B.rows());
  d.ncol = static_cast<size_t>(B.cols());
  d.nzmax = d.nrow * d.ncol;
  d.d = d.nrow;
  d.x = const_cast<double*>(B.data());
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

// An LLᵀ factorisation fails on a non-positive pivot, but simplicial LDLᵀ also completes for an
// indefinite matrix: its D (each column's first entry) must then be checked.
bool positive_pivots(const cholmod_factor& L) {
  if (L.is_ll) return true;
  const auto* p = static_cast<const int*>(L.p);
  const auto* x = static_cast<const double*>(L.x);
  for (size_t j = 0; j < L.n; ++j)
    if (!(x[p[j]] > 0)) return false;
  return true;
}

}  // namespace

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

bool SparseCholesky::compute(const Eigen::SparseMatrix<double>& A, Method method) {
  if (A.rows() != A.cols())
    throw InputError("SparseCholesky: the matrix is " + std::to_string(A.rows()) + "×" +
                     std::to_string(A.cols()) + ", not square");
  Impl& s = *impl_;
  s.release();
  size_ = static_cast<int>(A.rows());
  Eigen::SparseMatrix<double> compressed;
  const Eigen::SparseMatrix<double>* M = &A;
  if (!A.isCompressed()) {
    compressed = A;
    compressed.makeCompressed();
    M = &compressed;
  }
  s.common.supernodal = method == Method::Auto         ? CHOLMOD_AUTO
                        : method == Method::Supernodal ? CHOLMOD_SUPERNODAL
                                                       : CHOLMOD_SIMPLICIAL;
  // CHOLMOD goes supernodal from 40 flops per nonzero of L. On the shell systems
  // (bench_linear_shell, interleaved, a quiet 2-core machine, OpenBLAS) supernodal was 1.2× slower
  // than simplicial on the 10k-vertex ICT face (135 flops per nonzero) and a 10k grid (160),
  // and 1.8× and 2.6× faster at 50k and 100k vertices (355, 463): the switch sits between those.
  s.common.supernodal_switch = 250;
  cholmod_sparse view = view_lower(*M);
  s.factor = cholmod_analyze(&view, &s.common);
  if (s.factor) cholmod_factorize(&view, s.factor, &s.common);
  if (s.common.status == CHOLMOD_OUT_OF_MEMORY || !s.factor)
    throw SolveError("SparseCholesky: out of memory factoring a " + std::to_string(size_) + "×" +
                     std::to_string(size_) + " system");
  if (s.common.status != CHOLMOD_OK || s.factor->minor < s.factor->n ||
      !positive_pivots(*s.factor)) {
    s.release();
    return false;
  }
  return true;
}

double SparseCholesky::pivot_ratio() const {
  if (!impl_->factor) return 0.0;
  // CHOLMOD squares the ratio of L's diagonal for LLᵀ, so both forms give D's ratio.
  return cholmod_rcond(impl_->factor, &impl_->common);
}

bool SparseCholesky::supernodal() const {
  return impl_->factor && impl_->factor->is_super;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  if (!impl_->factor) throw SolveError("SparseCholesky::solve: no factorisation");
  if (B.rows() != size_)
    throw InputError("SparseCholesky::solve: " + std::to_string(B.rows()) +
                     " rows, the system has " + std::to_string(size_));
  if (B.cols() == 0) return Eigen::MatrixXd(B.rows(), 0);
  // A Common of its own per call: CHOLMOD writes its status and workspace there, so sharing the
  // factor's would race when solves run on several threads.
  cholmod_common common;
  start_quietly(common);
  cholmod_dense rhs = view_dense(B);
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, impl_->factor, &rhs, &common);
  if (!x) {
    cholmod_finish(&common);
    throw SolveError("SparseCholesky::solve: CHOLMOD failed (out of memory?)");
  }
  Eigen::MatrixXd X =
      Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), B.rows(), B.cols());
  cholmod_free_dense(&x, &common);
  cholmod_finish(&common);
  return X;
}

}  // namespace fg
