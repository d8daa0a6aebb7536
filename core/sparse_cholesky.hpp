// Sparse Cholesky factorisation of a symmetric positive definite matrix, by CHOLMOD (SuiteSparse).
// CHOLMOD's analysis picks the fill-reducing ordering (AMD, or METIS where it predicts less fill)
// and the method from the factor's predicted flops per nonzero: supernodal, with dense BLAS kernels
// on the factor's supernodes, where the factor is dense enough for them to pay (50k–100k vertices:
// 1.8–2.6× Eigen's SimplicialLDLT in wall time, bench_linear_shell), simplicial LDLᵀ otherwise (a
// 10k-vertex face: about 1.2× slower than Eigen's). One factorisation serves any number of solves.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace fg {

class SparseCholesky {
 public:
  // Auto: CHOLMOD's choice (the default everywhere); the others force one, for tests and benches.
  enum class Method { Auto, Simplicial, Supernodal };

  // A  #n×#n symmetric (both triangles stored, as Eigen builds them; only the lower one is read).
  // Returns false when A is not positive definite (or numerically so close to singular that a
  // pivot is not positive), and throws SolveError when CHOLMOD runs out of memory.
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  bool compute(const Eigen::SparseMatrix<double>& A, Method method = Method::Auto);

  // The smallest pivot over the largest, of the LDLᵀ form (for a supernodal LLᵀ, the squared
  // ratio of L's diagonal): how near singular A is. 0 before a successful compute.
  double pivot_ratio() const;

  // B  #n×#m right-hand sides → X  #n×#m with A·X = B. Safe to call from several threads at once.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  int size() const { return size_; }
  bool supernodal() const;  // which method CHOLMOD's analysis chose (for benchmarks and tests)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int size_ = 0;
};

}  // namespace fg
