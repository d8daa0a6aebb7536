#include "core/linear_shell.hpp"

#include <gtest/gtest.h>

#include "tests/support/temp_folder.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "core/io/obj.hpp"
#include "core/laplacian.hpp"
#include "core/mesh_topology.hpp"
#include "tests/support/grid_mesh.hpp"

namespace fg {
namespace {

constexpr int kCells = 24;  // (kCells+1)² vertices, the centre vertex is (12, 12)
int grid_vertex(int i, int j) {
  return j * (kCells + 1) + i;
}

// Vertices within `radius` of the origin.
std::vector<int> disk(const Mesh& mesh, double radius) {
  std::vector<int> inside;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.V.row(v).norm() <= radius) inside.push_back(v);
  return inside;
}

double max_abs(const Positions& P) {
  return P.cwiseAbs().maxCoeff();
}

ShellOptions stiffness(double ks, double kb, int inner_zero_rings = 0) {
  ShellOptions options;
  options.ks = ks;
  options.kb = kb;
  options.inner_zero_rings = inner_zero_rings;
  return options;
}

TEST(LinearShell, ConstantAtEveryConstraintGivesTheConstantField) {
  // Region = the whole patch, nothing held at zero: the constant field has zero energy, so it is
  // the unique minimiser whatever ks, kb.
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 0.3);
  const std::vector<int> constraints{grid_vertex(3, 4), grid_vertex(12, 12), grid_vertex(20, 7),
                                     grid_vertex(5, 21)};
  std::vector<int> all(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) all[v] = v;
  for (const double ks : {0.0, 0.01, 1.0}) {
    const LinearShell shell(mesh, all, constraints, stiffness(ks, 1.0));
    Positions prescribed(4, 3);
    prescribed.rowwise() = Eigen::RowVector3d(0.5, -1.0, 2.0);
    const Positions d = shell.solve(prescribed);
    EXPECT_LT((d.rowwise() - Eigen::RowVector3d(0.5, -1.0, 2.0)).cwiseAbs().maxCoeff(), 1e-9)
        << "ks = " << ks;
  }
}

TEST(LinearShell, InterpolatesZeroOutsideAndMinimisesTheEnergy) {
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 1.0);
  const std::vector<int> region = disk(mesh, 9.5);
  const std::vector<int> constraints{grid_vertex(12, 12), grid_vertex(9, 14), grid_vertex(15, 10)};
  const ShellOptions options = stiffness(0.05, 1.0);
  const LinearShell shell(mesh, region, constraints, options);
  Positions prescribed(3, 3);
  prescribed << 0, 0, 1, 0.2, -0.1, 0.5, -0.3, 0.0, -0.4;
  const Positions d = shell.solve(prescribed);

  for (int i = 0; i < 3; ++i) EXPECT_EQ(d.row(constraints[i]), prescribed.row(i));
  std::vector<char> in_region(mesh.num_vertices(), 0);
  for (const int v : region) in_region[v] = 1;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!in_region[v]) {
      EXPECT_EQ(d.row(v).squaredNorm(), 0.0) << "vertex " << v;
    }
  EXPECT_GT(max_abs(d), 0.4);

  // Independent check on the full mesh: (ks·L + kb·L·M̂⁻¹·L)·d vanishes at every free vertex.
  const Triangles T = mesh.triangulate();
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh.V, T);
  const Eigen::VectorXd m = lumped_mass(mesh.V, T);
  const Eigen::VectorXd inverse_mass = (m.mean() * m.cwiseInverse());
  const Eigen::MatrixXd Ld = L * Eigen::MatrixXd(d);
  const Eigen::MatrixXd Ad =
      options.ks * Ld + options.kb * (L * Eigen::MatrixXd(inverse_mass.asDiagonal() * Ld));
  ASSERT_EQ(shell.num_free(), static_cast<int>(region.size()) - 3);
  for (const int v : shell.free_vertices())
    EXPECT_LT(Ad.row(v).norm(), 1e-10) << "not stationary at free vertex " << v;
}

TEST(LinearShell, SymmetricInputsGiveSymmetricOutputs) {
  // The fan-triangulated grid is symmetric under the point reflection (i,j)→(24−i,24−j) and the
  // transpose (i,j)→(j,i); the region and constraints below are too.
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 1.0);
  const std::vector<int> region = disk(mesh, 10.2);
  const std::vector<int> constraints{grid_vertex(8, 8), grid_vertex(16, 16), grid_vertex(12, 12)};
  const LinearShell shell(mesh, region, constraints);
  Positions prescribed(3, 3);
  prescribed << 0, 0, 1, 0, 0, 1, 0, 0, -0.5;
  const Positions d = shell.solve(prescribed);
  double reflection_error = 0, transpose_error = 0;
  for (int j = 0; j <= kCells; ++j)
    for (int i = 0; i <= kCells; ++i) {
      const double z = d(grid_vertex(i, j), 2);
      reflection_error =
          std::max(reflection_error, std::abs(z - d(grid_vertex(kCells - i, kCells - j), 2)));
      transpose_error = std::max(transpose_error, std::abs(z - d(grid_vertex(j, i), 2)));
    }
  EXPECT_LT(reflection_error, 1e-12);
  EXPECT_LT(transpose_error, 1e-12);
  EXPECT_EQ(d.leftCols(2).cwiseAbs().maxCoeff(), 0.0) << "a z-only load moved x or y";
}

TEST(LinearShell, SinglePointLoadFallsOffSmoothly) {
  // One constraint at the centre of a disk: a bump that decays monotonically away from the load
  // to the clamped rim, without overshoot and with a flat (C¹) join at the rim.
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 1.0);
  const LinearShell shell(mesh, disk(mesh, 10.2), {grid_vertex(12, 12)});
  Positions prescribed(1, 3);
  prescribed << 0, 0, 1;
  const Positions d = shell.solve(prescribed);
  EXPECT_LE(d.col(2).maxCoeff(), 1.0 + 1e-12);
  EXPECT_GE(d.col(2).minCoeff(), -1e-3);
  for (int i = 13; i <= kCells; ++i)
    EXPECT_LE(d(grid_vertex(i, 12), 2), d(grid_vertex(i - 1, 12), 2) + 1e-12) << "i = " << i;
  // The last free vertex on the ray is much lower than its inner neighbour's step: slope → 0.
  const double last_step = d(grid_vertex(21, 12), 2) - d(grid_vertex(22, 12), 2);
  const double middle_step = d(grid_vertex(16, 12), 2) - d(grid_vertex(17, 12), 2);
  EXPECT_LT(last_step, 0.5 * middle_step);
}

TEST(LinearShell, ScalingTheMeshAndConstraintsScalesTheResult) {
  Mesh mesh = testing::grid_mesh(kCells, kCells, 0.7);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    mesh.V(v, 2) = 0.1 * mesh.V(v, 0) * mesh.V(v, 0) - 0.05 * mesh.V(v, 1) * mesh.V(v, 0);
  Mesh scaled = mesh;
  scaled.V *= 10.0;
  const std::vector<int> region = disk(mesh, 7.0);
  const std::vector<int> constraints{grid_vertex(12, 12), grid_vertex(10, 15)};
  Positions prescribed(2, 3);
  prescribed << 0.1, 0.2, 0.3, -0.2, 0.1, 0.05;
  const Positions d = LinearShell(mesh, region, constraints).solve(prescribed);
  const Positions d_scaled = LinearShell(scaled, region, constraints).solve(10.0 * prescribed);
  EXPECT_LT(max_abs(d_scaled - 10.0 * d), 1e-12 * max_abs(d_scaled));
}

TEST(LinearShell, ReusedFactorisationMatchesAFreshOne) {
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 1.0, false);
  const std::vector<int> region = disk(mesh, 11.0);
  const std::vector<int> constraints{grid_vertex(12, 12), grid_vertex(7, 12), grid_vertex(16, 9)};
  const LinearShell shell(mesh, region, constraints);
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  for (int shape = 0; shape < 4; ++shape) {
    Positions prescribed(3, 3);
    for (int k = 0; k < 9; ++k) prescribed(k / 3, k % 3) = normal(random);
    const Positions reused = shell.solve(prescribed);
    const Positions fresh = LinearShell(mesh, region, constraints).solve(prescribed);
    EXPECT_EQ(max_abs(reused - fresh), 0.0) << "shape " << shape;
  }
}

TEST(LinearShell, ConcurrentSolvesMatchSequentialOnes) {
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 1.0);
  const std::vector<int> constraints{grid_vertex(12, 12), grid_vertex(6, 18)};
  const LinearShell shell(mesh, disk(mesh, 11.0), constraints);
  std::vector<Positions> inputs, sequential, concurrent(8);
  for (int k = 0; k < 8; ++k) {
    inputs.push_back(Positions::Constant(2, 3, 0.1 * (k + 1)));
    sequential.push_back(shell.solve(inputs.back()));
  }
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([&, k] { concurrent[k] = shell.solve(inputs[k]); });
  for (auto& thread : threads) thread.join();
  for (int k = 0; k < 8; ++k) EXPECT_EQ(max_abs(concurrent[k] - sequential[k]), 0.0);
}

TEST(LinearShell, InnerZeroRingsHoldTheRegionsMargin) {
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 1.0);
  const std::vector<int> region = disk(mesh, 10.2);
  const LinearShell shell(mesh, region, {grid_vertex(12, 12)}, stiffness(0.01, 1.0, 2));
  Positions prescribed(1, 3);
  prescribed << 0, 0, 1;
  const Positions d = shell.solve(prescribed);
  std::vector<int> outside;
  std::vector<char> in_region(mesh.num_vertices(), 0);
  for (const int v : region) in_region[v] = 1;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!in_region[v]) outside.push_back(v);
  const std::vector<int> margin = vertex_rings(vertex_adjacency(mesh), outside, 2);
  ASSERT_FALSE(margin.empty());
  for (const int v : margin) EXPECT_EQ(d(v, 2), 0.0) << "vertex " << v;
  EXPECT_EQ(shell.num_free(), static_cast<int>(region.size() - margin.size()) - 1);
}

TEST(LinearShell, HoldOuterBorderClampsTheRim) {
  const Mesh mesh = testing::grid_mesh(kCells, kCells, 1.0);
  std::vector<int> all(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) all[v] = v;
  const std::vector<int> constraints{grid_vertex(12, 12), grid_vertex(3, 12)};
  Positions prescribed(2, 3);
  prescribed << 0, 0, 1, 0, 0, 1;
  ShellOptions held;
  held.hold_outer_border = true;
  const Positions free_rim = LinearShell(mesh, all, constraints).solve(prescribed);
  const LinearShell shell(mesh, all, constraints, held);
  const Positions clamped = shell.solve(prescribed);
  EXPECT_EQ(shell.num_free(), (kCells - 1) * (kCells - 1) - 2);
  for (int i = 0; i <= kCells; ++i) {
    EXPECT_EQ(clamped(grid_vertex(i, 0), 2), 0.0);
    EXPECT_EQ(clamped(grid_vertex(0, i), 2), 0.0);
  }
  EXPECT_GT(free_rim(grid_vertex(0, 12), 2), 0.5) << "a free rim follows the nearby constraint";
}

TEST(LinearShell, FloatingIslandIsHeldAtZero) {
  // Two separate patches in one mesh; the second has no constraint and no outside neighbour.
  Mesh mesh = testing::grid_mesh(6, 6);
  const Mesh second = testing::grid_mesh(4, 4);
  const int offset = mesh.num_vertices();
  mesh.V.conservativeResize(offset + second.num_vertices(), 3);
  mesh.V.bottomRows(second.num_vertices()) = second.V.rowwise() + Eigen::RowVector3d(20, 0, 0);
  for (const int size : second.face_sizes) mesh.face_sizes.push_back(size);
  for (const int v : second.face_vertices) mesh.face_vertices.push_back(v + offset);
  std::vector<int> all(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) all[v] = v;
  const LinearShell shell(mesh, all, {24});
  EXPECT_EQ(shell.num_held_islands(), 1);
  Positions prescribed(1, 3);
  prescribed << 1, 1, 1;
  const Positions d = shell.solve(prescribed);
  EXPECT_LT((d.topRows(offset).array() - 1.0).abs().maxCoeff(), 1e-9);
  EXPECT_EQ(max_abs(d.bottomRows(second.num_vertices())), 0.0);
}

TEST(LinearShell, IctLowerFaceIsStationaryAndScaleFree) {
  // Real quads (triangulated, with obtuse angles), real open borders (mouth, rim): the solution
  // must still be stationary for the full-mesh operator at every free vertex, zero above the
  // region, and scale with the mesh.
  const std::filesystem::path dir = std::filesystem::path(FACEGRAPH_DATA_DIR) / "ict-face";
  if (!std::filesystem::exists(dir / "generic_neutral_mesh.obj"))
    GTEST_SKIP() << "ICT face data absent: " << dir;
  const Mesh mesh = read_obj(dir / "generic_neutral_mesh.obj");
  std::ifstream file(dir / "landmarks.json");
  const auto landmarks =
      nlohmann::json::parse(file).at("landmarks_multipie68").get<std::vector<int>>();
  std::vector<int> region, constraints;
  const double nose_tip_y = mesh.V(landmarks[30], 1);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.V(v, 1) < nose_tip_y) region.push_back(v);
  for (int k = 0; k < 68; ++k)
    if (k <= 16 || k >= 48) constraints.push_back(landmarks[k]);
  Positions prescribed = Positions::Zero(static_cast<int>(constraints.size()), 3);
  std::mt19937 random(2);
  std::normal_distribution<double> normal(0.0, 0.3);
  for (int i = 0; i < prescribed.size(); ++i) prescribed.data()[i] = normal(random);

  const ShellOptions options;
  const LinearShell shell(mesh, region, constraints, options);
  EXPECT_EQ(shell.num_held_islands(), 0);
  const Positions d = shell.solve(prescribed);
  // (The upper jaw-line landmarks lie above the nose tip: prescribed, so not zero.)
  std::vector<char> prescribed_vertex(mesh.num_vertices(), 0);
  for (const int v : constraints) prescribed_vertex[v] = 1;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.V(v, 1) >= nose_tip_y && !prescribed_vertex[v]) {
      ASSERT_EQ(d.row(v).squaredNorm(), 0.0) << "vertex " << v;
    }
  }

  const Triangles T = mesh.triangulate();
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh.V, T);
  const Eigen::VectorXd m = lumped_mass(mesh.V, T);
  const Eigen::VectorXd inverse_mass = m.mean() * m.cwiseInverse();
  const Eigen::MatrixXd Ld = L * Eigen::MatrixXd(d);
  const Eigen::MatrixXd Ad =
      options.ks * Ld + options.kb * (L * Eigen::MatrixXd(inverse_mass.asDiagonal() * Ld));
  double worst = 0;
  for (const int v : shell.free_vertices()) worst = std::max(worst, Ad.row(v).norm());
  EXPECT_LT(worst, 1e-9 * Ad.cwiseAbs().maxCoeff() + 1e-12) << "not stationary";

  Mesh scaled = mesh;
  scaled.V *= 10.0;
  const Positions d_scaled = LinearShell(scaled, region, constraints).solve(10.0 * prescribed);
  EXPECT_LT(max_abs(d_scaled - 10.0 * d), 1e-11 * max_abs(d_scaled));
}

TEST(LinearShell, BadInputsNameTheParameter) {
  const Mesh mesh = testing::grid_mesh(4, 4);
  const std::vector<int> region{6, 7, 8, 11, 12, 13};
  EXPECT_INPUT_ERROR(LinearShell(mesh, region, {12, 12}), "constrained_vertices[1]");
  EXPECT_INPUT_ERROR(LinearShell(mesh, region, {99}), "constrained_vertices[0]");
  EXPECT_INPUT_ERROR(LinearShell(mesh, {6, -1}, {12}), "region_vertices[1]");
  EXPECT_INPUT_ERROR(LinearShell(mesh, region, {12}, stiffness(-1, 1)), "ks");
  EXPECT_INPUT_ERROR(LinearShell(mesh, region, {12}, stiffness(0, 0)), "kb");
  const LinearShell shell(mesh, region, {12});
  EXPECT_INPUT_ERROR(shell.solve(Positions::Zero(2, 3)), "constrained_displacements");
  Positions nan_row = Positions::Zero(1, 3);
  nan_row(0, 1) = std::nan("");
  EXPECT_INPUT_ERROR(shell.solve(nan_row), "constrained_displacements");
}

}  // namespace
}  // namespace fg
