#include "core/sparse_cholesky.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>
#include <thread>
#include <vector>

#include "core/blas_threads.hpp"
#include "core/error.hpp"
#include "core/laplacian.hpp"
#include "tests/support/grid_mesh.hpp"

namespace fg {
namespace {

using Method = SparseCholesky::Method;

// The bending-and-stretching shape of a shell system: L + LᵀM⁻¹L plus a diagonal that makes it
// definite, on a grid of (cells+1)² vertices.
Eigen::SparseMatrix<double> shell_like(int cells) {
  const Mesh mesh = testing::grid_mesh(cells, cells, 1.0 / cells);
  const Triangles T = mesh.triangulate();
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh.V, T);
  const Eigen::VectorXd mass = lumped_mass(mesh.V, T);
  Eigen::SparseMatrix<double> A =
      L + Eigen::SparseMatrix<double>(L.transpose() * mass.cwiseInverse().asDiagonal() * L);
  Eigen::SparseMatrix<double> shift(A.rows(), A.cols());
  shift.setIdentity();
  A += 1e-3 * A.diagonal().mean() * shift;
  A.makeCompressed();
  return A;
}

TEST(SparseCholesky, EveryMethodSolvesAsEigensLdlt) {
  const Eigen::SparseMatrix<double> A = shell_like(40);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  const Eigen::MatrixXd reference = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(A).solve(B);
  for (Method method : {Method::Auto, Method::Simplicial, Method::Supernodal}) {
    SparseCholesky chol;
    ASSERT_TRUE(chol.compute(A, method));
    if (method != Method::Auto) {
      EXPECT_EQ(chol.supernodal(), method == Method::Supernodal);
    }
    const Eigen::MatrixXd X = chol.solve(B);
    EXPECT_LT((X - reference).norm(), 1e-9 * reference.norm());
    EXPECT_LT((A * X - B).norm(), 1e-9 * B.norm());
  }
}

TEST(SparseCholesky, PivotRatioIsTheSameForBothMethods) {
  // diag(4, 1e-4·4, 2): pivots of LDLᵀ 4, 4e-4, 2, so the ratio is 1e-4 whichever form is kept.
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 4;
  A.insert(1, 1) = 4e-4;
  A.insert(2, 2) = 2;
  A.makeCompressed();
  for (Method method : {Method::Simplicial, Method::Supernodal}) {
    SparseCholesky chol;
    ASSERT_TRUE(chol.compute(A, method));
    EXPECT_NEAR(chol.pivot_ratio(), 1e-4, 1e-12) << "supernodal " << chol.supernodal();
  }
}

TEST(SparseCholesky, AnIndefiniteMatrixIsRefused) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1;
  A.insert(0, 1) = 2;
  A.insert(1, 0) = 2;
  A.insert(1, 1) = 1;  // eigenvalues 3 and −1
  A.makeCompressed();
  for (Method method : {Method::Simplicial, Method::Supernodal}) {
    SparseCholesky chol;
    EXPECT_FALSE(chol.compute(A, method));
    EXPECT_EQ(chol.pivot_ratio(), 0.0);
    EXPECT_THROW(chol.solve(Eigen::MatrixXd::Ones(2, 1)), SolveError);
  }
  SparseCholesky chol;
  Eigen::SparseMatrix<double> rectangular(2, 3);
  EXPECT_THROW(chol.compute(rectangular), InputError);
}

TEST(SparseCholesky, AnUncompressedMatrixAndAnEmptySystemWork) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.reserve(Eigen::VectorXi::Constant(2, 4));  // leaves free space: not compressed
  A.insert(0, 0) = 2;
  A.insert(1, 1) = 8;
  ASSERT_FALSE(A.isCompressed());
  SparseCholesky chol;
  ASSERT_TRUE(chol.compute(A));
  EXPECT_TRUE(chol.solve(Eigen::Vector2d(2, 8)).isApprox(Eigen::Vector2d(1, 1)));
  EXPECT_THROW(chol.solve(Eigen::MatrixXd::Ones(3, 1)), InputError);
  EXPECT_EQ(chol.solve(Eigen::MatrixXd(2, 0)).cols(), 0);
}

TEST(SparseCholesky, SolvesFromSeveralThreadsAtOnceAgreeWithOneThread) {
  const Eigen::SparseMatrix<double> A = shell_like(60);
  SparseCholesky chol;
  ASSERT_TRUE(chol.compute(A, Method::Supernodal));
  std::vector<Eigen::MatrixXd> B, serial, parallel(8);
  for (int t = 0; t < 8; ++t) {
    B.push_back(Eigen::MatrixXd::Random(A.rows(), 3));
    serial.push_back(chol.solve(B.back()));
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      for (int repeat = 0; repeat < 4; ++repeat)
        parallel[static_cast<size_t>(t)] = chol.solve(B[static_cast<size_t>(t)]);
    });
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < 8; ++t)
    EXPECT_EQ(parallel[static_cast<size_t>(t)], serial[static_cast<size_t>(t)]);
}

// Factorisations and solves of the same system on several threads at once, each compared with
// one thread's.
void expect_concurrent_factorisations_agree() {
  const Eigen::SparseMatrix<double> A = shell_like(60);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  SparseCholesky one;
  ASSERT_TRUE(one.compute(A, Method::Supernodal));
  const Eigen::MatrixXd expected = one.solve(B);
  std::vector<Eigen::MatrixXd> solved(4);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < solved.size(); ++t)
    threads.emplace_back([&, t] {
      for (int repeat = 0; repeat < 3; ++repeat) {
        SparseCholesky chol;
        if (chol.compute(A, Method::Supernodal)) solved[t] = chol.solve(B);
      }
    });
  for (std::thread& t : threads) t.join();
  for (const Eigen::MatrixXd& X : solved) EXPECT_EQ(X, expected);
}

// The shell factors regions on several threads: factorisations at once must agree too. (This and
// the test above fail with a BLAS that is not safe to call from several threads, such as
// OpenBLAS's serial build; its threaded one is.)
TEST(SparseCholesky, FactorisationsOnSeveralThreadsAgreeWithOneThread) {
  expect_concurrent_factorisations_agree();
}

// The programs keep the BLAS on its calling thread (core/blas_threads.hpp): still safe then.
TEST(SparseCholesky, FactorisationsOnSeveralThreadsAgreeWithTheBlasOnCallingThreads) {
  keep_blas_on_calling_thread();
  expect_concurrent_factorisations_agree();
}

}  // namespace
}  // namespace fg
