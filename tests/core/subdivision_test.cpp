#include "core/subdivision.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace fg {
namespace {

// An n×n grid of quads in the z=0 plane, (n+1)² vertices, with a bump in the middle.
Mesh quad_grid(int n) {
  Mesh mesh;
  mesh.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      mesh.V.row(j * (n + 1) + i) << x, y,
          0.1 * std::exp(-20 * ((x - .5) * (x - .5) + (y - .5) * (y - .5)));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      mesh.face_sizes.push_back(4);
      mesh.face_vertices.insert(mesh.face_vertices.end(), {a, a + 1, a + n + 2, a + n + 1});
    }
  return mesh;
}

Mesh tetrahedron() {
  Mesh mesh;
  mesh.V.resize(4, 3);
  mesh.V << 1, 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1;
  mesh.face_sizes = {3, 3, 3, 3};
  mesh.face_vertices = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
  return mesh;
}

TEST(Subdivision, CatmullClarkQuadCountsAndPartitionOfUnity) {
  const Mesh grid = quad_grid(4);
  for (int level = 0; level <= 3; ++level) {
    const SubdivisionOperator op = make_subdivision_operator(grid, {level});
    EXPECT_EQ(op.scheme, SubdivisionScheme::CatmullClark);
    const int faces_expected = 16 * (1 << (2 * level));
    const int side = 4 * (1 << level);
    EXPECT_EQ(static_cast<int>(op.face_sizes.size()), faces_expected) << "level " << level;
    EXPECT_EQ(op.S.rows(), (side + 1) * (side + 1)) << "level " << level;
    for (int size : op.face_sizes) EXPECT_EQ(size, 4);
    const Eigen::VectorXd row_sums = op.S * Eigen::VectorXd::Ones(op.S.cols());
    EXPECT_NEAR((row_sums.array() - 1.0).abs().maxCoeff(), 0.0, 1e-12);
    op.refine(grid.V).validate("refined grid");
  }
}

TEST(Subdivision, BoundaryCornersStayPut) {
  const Mesh grid = quad_grid(3);
  const Mesh fine = make_subdivision_operator(grid, {2}).refine(grid.V);
  // Corners are sharp with EDGE_AND_CORNER boundaries: some refined vertex sits exactly on each.
  for (int corner : {0, 3, 12, 15}) {
    const double distance = (fine.V.rowwise() - grid.V.row(corner)).rowwise().norm().minCoeff();
    EXPECT_LT(distance, 1e-12) << "corner " << corner;
  }
}

TEST(Subdivision, LoopOnTrianglesShrinksTowardsTheLimit) {
  const Mesh tet = tetrahedron();
  const SubdivisionOperator op = make_subdivision_operator(tet, {2});
  EXPECT_EQ(op.scheme, SubdivisionScheme::Loop);
  EXPECT_EQ(op.face_sizes.size(), 4u * 16u);
  const Mesh fine = op.refine(tet.V);
  // Loop smoothing pulls every vertex strictly inside the control hull's circumsphere.
  EXPECT_LT(fine.V.rowwise().norm().maxCoeff(), std::sqrt(3.0) - 1e-3);
}

TEST(Subdivision, RigDeltasAreCarriedLinearly) {
  Rig rig;
  rig.neutral = quad_grid(4);
  Positions lift = Positions::Zero(rig.num_vertices(), 3);
  lift.col(2).setConstant(0.5);
  Positions sideways = Positions::Zero(rig.num_vertices(), 3);
  sideways(12, 0) = 1.0;
  rig.add_shape_delta("lift", lift, "test");
  rig.add_shape_delta("poke", sideways, "test");
  rig.regions.names = {"upper", "lower"};
  for (int v = 0; v < rig.num_vertices(); ++v)
    rig.regions.vertex_region.push_back(rig.neutral.V(v, 1) > 0.5 ? 0 : 1);

  const Rig fine = subdivide_rig(rig, {1});
  fine.validate("subdivided rig");
  ASSERT_EQ(fine.shape_names, rig.shape_names);
  // A constant delta stays constant (partition of unity).
  EXPECT_NEAR((fine.deltas[0].col(2).array() - 0.5).abs().maxCoeff(), 0.0, 1e-12);
  // Refining the posed coarse mesh equals posing the refined rig (linearity).
  Eigen::VectorXd w(2);
  w << 0.3, 0.7;
  const SubdivisionOperator op = make_subdivision_operator(rig.neutral, {1});
  const Positions direct = op.S * rig.evaluate(w);
  EXPECT_LT((direct - fine.evaluate(w)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(fine.deltas[1].col(0).maxCoeff(), 0.1);  // the poke spreads to new vertices
}

TEST(Subdivision, BadOptionsAreNamed) {
  const Mesh grid = quad_grid(2);
  try {
    make_subdivision_operator(grid, {4});
    FAIL() << "levels 4 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("levels"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_subdivision_operator(grid, {1, SubdivisionScheme::Loop}), InputError);
}

}  // namespace
}  // namespace fg
