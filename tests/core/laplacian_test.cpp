#include "core/laplacian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/error.hpp"
#include "tests/support/grid_mesh.hpp"

namespace fg {
namespace {

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& L) {
  return Eigen::MatrixXd(L);
}

// Unit square split along the 0–2 diagonal: right angles at 1 and 3, 45° elsewhere.
TEST(CotangentLaplacian, HandComputedSquare) {
  Positions V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Triangles T(2, 3);
  T << 0, 1, 2, 0, 2, 3;
  const Eigen::MatrixXd L = dense(cotangent_laplacian(V, T));
  // Each side is opposite one 45° corner (cot 1 → weight ½); the diagonal is opposite two right
  // angles (cot 0).
  Eigen::MatrixXd expected(4, 4);
  expected << 1, -0.5, 0, -0.5,  //
      -0.5, 1, -0.5, 0,          //
      0, -0.5, 1, -0.5,          //
      -0.5, 0, -0.5, 1;
  EXPECT_LT((L - expected).cwiseAbs().maxCoeff(), 1e-15) << L;

  const Eigen::VectorXd m = lumped_mass(V, T);
  EXPECT_NEAR(m[0], 1.0 / 3, 1e-15);
  EXPECT_NEAR(m[1], 1.0 / 6, 1e-15);
  EXPECT_NEAR(m[2], 1.0 / 3, 1e-15);
  EXPECT_NEAR(m[3], 1.0 / 6, 1e-15);
  EXPECT_NEAR(mean_edge_length(V, T), (4 + std::sqrt(2.0)) / 5, 1e-15);
}

// Obtuse triangle (0,0)-(2,0)-(1,½): cot at the apex = −¾, at each base corner = 2.
TEST(CotangentLaplacian, HandComputedObtuseTriangleKeepsNegativeWeight) {
  Positions V(3, 3);
  V << 0, 0, 0, 2, 0, 0, 1, 0.5, 0;
  Triangles T(1, 3);
  T << 0, 1, 2;
  const Eigen::MatrixXd L = dense(cotangent_laplacian(V, T));
  EXPECT_NEAR(L(0, 1), 0.375, 1e-15);  // −½·(−¾)
  EXPECT_NEAR(L(0, 2), -1.0, 1e-15);   // −½·2
  EXPECT_NEAR(L(1, 2), -1.0, 1e-15);
  EXPECT_NEAR(L(0, 0), 0.625, 1e-15);
  EXPECT_NEAR(L(2, 2), 2.0, 1e-15);
  EXPECT_NEAR(lumped_mass(V, T).sum(), 0.5, 1e-15);
}

TEST(CotangentLaplacian, PositiveSemidefiniteWithConstantNullSpace) {
  // A jittered, bumpy grid has obtuse triangles; L must stay symmetric PSD with L·1 = 0 and a
  // one-dimensional null space (the mesh is connected).
  Mesh mesh = testing::grid_mesh(9, 8, 1.0, false);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.35, 0.35);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    mesh.V(v, 0) += jitter(random);
    mesh.V(v, 1) += jitter(random);
    mesh.V(v, 2) = 0.8 * std::sin(mesh.V(v, 0)) * std::cos(0.7 * mesh.V(v, 1));
  }
  const Triangles T = mesh.triangulate();
  const Eigen::MatrixXd L = dense(cotangent_laplacian(mesh.V, T));
  bool has_obtuse_weight = false;
  for (int i = 0; i < L.rows(); ++i)
    for (int j = 0; j < L.cols(); ++j) has_obtuse_weight |= (i != j && L(i, j) > 0);
  EXPECT_TRUE(has_obtuse_weight) << "the fixture should exercise negative cotangents";
  EXPECT_LT((L - L.transpose()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((L * Eigen::VectorXd::Ones(L.rows())).cwiseAbs().maxCoeff(), 1e-12);

  // With L·1 = 0, writing x = c·1 + y (y_last = 0) gives xᵀLx = yᵀL'y for the leading minor L'
  // (last vertex removed): L' positive definite ⇔ L PSD with exactly the constants as null space.
  const Eigen::Index n = L.rows();
  const Eigen::LLT<Eigen::MatrixXd> minor(L.topLeftCorner(n - 1, n - 1));
  EXPECT_EQ(minor.info(), Eigen::Success) << "L is not PSD or its null space exceeds the constants";
  const Eigen::VectorXd pivots = Eigen::MatrixXd(minor.matrixL()).diagonal();
  EXPECT_GT(pivots.minCoeff(), 1e-4 * pivots.maxCoeff());
}

TEST(CotangentLaplacian, MassSumsToTheArea) {
  const Mesh mesh = testing::grid_mesh(6, 4, 0.5);
  const Eigen::VectorXd m = lumped_mass(mesh.V, mesh.triangulate());
  EXPECT_NEAR(m.sum(), 3.0 * 2.0, 1e-12);
  EXPECT_GT(m.minCoeff(), 0);
}

TEST(CotangentLaplacian, DegenerateAndNeedleTrianglesStayFinite) {
  Positions V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0,  // 0,1,2 collinear: zero area
      0, 1, 0, 1, 1e-9, 0;         // 4 makes a needle with 0 and 2
  Triangles T(3, 3);
  T << 0, 1, 2, 0, 2, 4, 0, 4, 3;
  const CotangentOptions options;
  const Eigen::MatrixXd L = dense(cotangent_laplacian(V, T, options));
  EXPECT_TRUE(L.allFinite());
  EXPECT_EQ(L(0, 1), 0.0) << "the collinear triangle must contribute nothing";
  EXPECT_LE(L.cwiseAbs().maxCoeff(), options.max_cotangent + 2) << "needle weight not clamped";
  EXPECT_TRUE(lumped_mass(V, T).allFinite());
}

TEST(CotangentLaplacian, IndexOutOfRangeNamesTheArgument) {
  Positions V(3, 3);
  V.setZero();
  Triangles T(1, 3);
  T << 0, 1, 3;
  try {
    cotangent_laplacian(V, T);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("T(0,2)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(lumped_mass(V, T), InputError);
}

}  // namespace
}  // namespace fg
