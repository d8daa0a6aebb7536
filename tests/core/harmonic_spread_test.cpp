#include "core/harmonic_spread.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/grid_mesh.hpp"

namespace fg {
namespace {

// On a flat grid the cotangent Laplacian is exact for linear functions: a linear field fixed on
// the border comes back inside (up to the tiny regularisation), two fields at once.
TEST(HarmonicSpread, ReproducesALinearFieldFromTheBorder) {
  const Mesh grid = testing::grid_mesh(12, 9, 0.5, false);
  const int nx = 13, ny = 10;
  std::vector<int> border;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) border.push_back(j * nx + i);
  const auto linear = [&](int v, int field) {
    return field == 0 ? grid.V(v, 0) + 2 * grid.V(v, 1) : 3 - grid.V(v, 1);
  };
  Eigen::MatrixXd values(Eigen::Index(border.size()), 2);
  for (size_t k = 0; k < border.size(); ++k)
    for (int c = 0; c < 2; ++c) values(Eigen::Index(k), c) = linear(border[k], c);
  const HarmonicSpread spread(grid.V, grid.triangulate(), border);
  const Eigen::MatrixXd out = spread.apply(values);
  ASSERT_EQ(out.rows(), grid.num_vertices());
  for (int v = 0; v < grid.num_vertices(); ++v)
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(out(v, c), linear(v, c), 1e-6) << v;
}

// A few markers: the known values are kept, the rest lies between them (maximum principle),
// repeated vertices average, and a separate part with no marker gets 0.
TEST(HarmonicSpread, KeepsKnownValuesStaysInRangeAndZeroesUnmarkedParts) {
  Mesh two = testing::grid_mesh(8, 8, 1.0, false);
  const int n = two.num_vertices();
  Mesh other = testing::grid_mesh(2, 2, 1.0, false);
  two.V.conservativeResize(n + other.num_vertices(), 3);
  two.V.bottomRows(other.num_vertices()) = other.V.rowwise() + Eigen::RowVector3d(20, 0, 0);
  for (int c : other.face_vertices) two.face_vertices.push_back(c + n);
  two.face_sizes.insert(two.face_sizes.end(), other.face_sizes.begin(), other.face_sizes.end());
  const std::vector<int> known = {0, 40, 80, 40};
  Eigen::MatrixXd values(4, 1);
  values << 1.0, 4.0, 2.0, 6.0;
  const Eigen::VectorXd out = HarmonicSpread(two.V, two.triangulate(), known).apply(values);
  EXPECT_NEAR(out(0), 1.0, 1e-12);
  EXPECT_NEAR(out(40), 5.0, 1e-12);  // mean of 4 and 6
  EXPECT_NEAR(out(80), 2.0, 1e-12);
  for (int v = 0; v < n; ++v) {
    EXPECT_GE(out(v), 1.0 - 1e-9) << v;
    EXPECT_LE(out(v), 5.0 + 1e-9) << v;
  }
  for (int v = n; v < two.num_vertices(); ++v) EXPECT_NEAR(out(v), 0.0, 1e-9) << v;
}

TEST(HarmonicSpread, BadInputsNameWhatIsWrong) {
  const Mesh grid = testing::grid_mesh(2, 2);
  EXPECT_THROW(HarmonicSpread(grid.V, grid.triangulate(), {}), InputError);
  EXPECT_THROW(HarmonicSpread(grid.V, grid.triangulate(), {99}), InputError);
  const HarmonicSpread spread(grid.V, grid.triangulate(), {0, 8});
  EXPECT_THROW(spread.apply(Eigen::MatrixXd::Zero(3, 1)), InputError);
}

}  // namespace
}  // namespace fg
