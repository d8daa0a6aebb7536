// Building blocks of the supplemental-shape stage: region assignment, marker basis, residuals,
// clustering, closest-point correspondence, sculpting through the inverse warp and the shell.
#include "core/supplemental.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "core/cluster_representatives.hpp"
#include "core/dense_expression_residual.hpp"
#include "core/error.hpp"
#include "core/error_stats.hpp"
#include "core/limit_marker_error.hpp"
#include "core/marker_basis.hpp"
#include "core/mesh_topology.hpp"
#include "core/region_assignment.hpp"
#include "tests/support/grid_mesh.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

MarkerSet two_region_markers() {
  MarkerSet s;
  s.markers = {{"a", 0, "", 0, "upper"},
               {"b", 1, "", 1, "upper"},
               {"c", 2, "", 2, "lower"},
               {"d", 3, "", 3, "lower"}};
  return s;
}

Rig four_vertex_rig() {
  Rig rig;
  rig.neutral = testing::grid_mesh(1, 1);
  Positions upper_only = Positions::Zero(4, 3), shared = Positions::Zero(4, 3),
            lower_mostly = Positions::Zero(4, 3), still = Positions::Zero(4, 3);
  upper_only.row(0) << 0, 0, 1;
  shared.row(1) << 0, 0, 1;
  shared.row(2) << 0, 0, 1;
  lower_mostly.row(3) << 0, 0, 1;
  lower_mostly.row(0) << 0, 0, 0.1;  // 1% of its energy in upper
  rig.add_shape_delta("upper_only", upper_only, "t");
  rig.add_shape_delta("shared", shared, "t");
  rig.add_shape_delta("lower_mostly", lower_mostly, "t");
  rig.add_shape_delta("still", still, "t");
  return rig;
}

TEST(Supplemental, MarkerRegionsListMarkersAndRows) {
  const MarkerRegions r = marker_regions(two_region_markers());
  ASSERT_EQ(r.size(), 2);
  EXPECT_EQ(r.names[0], "upper");
  EXPECT_EQ(r.markers[1], (std::vector<int>{2, 3}));
  EXPECT_EQ(r.rows(1), (std::vector<int>{6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(r.marker_region, (std::vector<int>{0, 0, 1, 1}));
}

TEST(Supplemental, ShapesGoToTheRegionsHoldingTheirEnergy) {
  const Rig rig = four_vertex_rig();
  const MarkerRegions regions = marker_regions(two_region_markers());
  const auto a = assign_shapes_to_regions(rig, {0, 1, 2, 3}, regions, 0.25);
  EXPECT_EQ(a[0], (std::vector<int>{0}));
  EXPECT_EQ(a[1], (std::vector<int>{0, 1}));  // equal energy in both
  EXPECT_EQ(a[2], (std::vector<int>{1}));     // 1% in upper is below the threshold
  EXPECT_TRUE(a[3].empty());                  // moves no marker
  EXPECT_EQ(assign_shapes_to_regions(rig, {0, 1, 2, 3}, regions, 0.0)[2], (std::vector<int>{0, 1}));
  EXPECT_EQ(assign_shapes_to_regions(rig, {0, 1, 2, 3}, regions, 1.0)[1], (std::vector<int>{0, 1}));
  EXPECT_INPUT_ERROR(assign_shapes_to_regions(rig, {0, 1, 2, 3}, regions, 1.5),
                     "shared_region_fraction");

  const Eigen::MatrixXd full = marker_basis(rig, {0, 1, 2, 3}, regions);
  const Eigen::MatrixXd masked = marker_basis(rig, {0, 1, 2, 3}, regions, a);
  ASSERT_EQ(full.rows(), 12);
  ASSERT_EQ(full.cols(), 4);
  EXPECT_DOUBLE_EQ(full(3 * 0 + 2, 2), 0.1);    // lower_mostly at marker a (z)
  EXPECT_DOUBLE_EQ(masked(3 * 0 + 2, 2), 0.0);  // masked: a is in upper, the shape is not
  EXPECT_DOUBLE_EQ(masked(3 * 3 + 2, 2), 1.0);
  EXPECT_DOUBLE_EQ(masked(3 * 1 + 2, 1), 1.0);
  EXPECT_DOUBLE_EQ(masked(3 * 2 + 2, 1), 1.0);
}

TEST(Supplemental, VertexRegionsFromTheRigOrFromNearestMarkers) {
  Rig rig;
  rig.neutral = testing::grid_mesh(4, 4);  // 25 vertices, y from -2 to 2
  MarkerSet markers;
  markers.markers = {{"top", 22, "", 22, "upper"}, {"bottom", 2, "", 2, "lower"}};
  const MarkerRegions mr = marker_regions(markers);
  const Regions derived = target_vertex_regions(rig, markers, mr);
  EXPECT_EQ(derived.vertex_region[24], 0);  // top row
  EXPECT_EQ(derived.vertex_region[0], 1);   // bottom row
  rig.regions.names = {"lower", "upper"};   // other order: mapped by name
  rig.regions.vertex_region.assign(25, 0);
  rig.regions.vertex_region[24] = 1;
  const Regions given = target_vertex_regions(rig, markers, mr);
  EXPECT_EQ(given.names, mr.names);
  EXPECT_EQ(given.vertex_region[24], 0);
  EXPECT_EQ(given.vertex_region[0], 1);
  rig.regions.names = {"lower", "brows"};
  EXPECT_INPUT_ERROR(target_vertex_regions(rig, markers, mr), "upper");
}

TEST(Supplemental, ErrorStatsAndDeltaColumns) {
  Eigen::VectorXd e(6);
  e << 3, 4, 0, 0, 0, 0;
  EXPECT_DOUBLE_EQ(marker_error_stats(e).rms, std::sqrt(25.0 / 2));
  EXPECT_DOUBLE_EQ(marker_error_stats(e).max, 5.0);
  EXPECT_DOUBLE_EQ(marker_error_stats(e, {1}).rms, 0.0);
  Positions n = Positions::Zero(2, 3), f = Positions::Zero(2, 3);
  f.row(1) << 1, 2, 3;
  const Eigen::MatrixXd D = marker_delta_columns({f, n}, n);
  EXPECT_EQ(D.col(0).tail(3), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(D.col(1).norm(), 0.0);
  EXPECT_EQ(marker_rows(D.col(0), {1}).row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_INPUT_ERROR(marker_delta_columns({Positions::Zero(3, 3)}, n), "frame 0");
}

TEST(Supplemental, LimitMarkerErrorStopsOnTheSegmentWhereTheSlackRunsOut) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Index rows = 12, K = 4, F = 30;
  Eigen::MatrixXd B(rows, K), D(rows, F), W_anchor(F, K), W_fit(F, K);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = u(rng) - 0.5;
  for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = u(rng) - 0.5;
  for (Eigen::Index i = 0; i < W_anchor.size(); ++i) W_anchor.data()[i] = u(rng);
  for (Eigen::Index i = 0; i < W_fit.size(); ++i) W_fit.data()[i] = u(rng);
  const double slack = 0.05;
  const Eigen::MatrixXd W = limit_marker_error(B, D, W_anchor, W_fit, slack);
  int limited = 0;
  for (Eigen::Index f = 0; f < F; ++f) {
    const double e0 = (D.col(f) - B * W_anchor.row(f).transpose()).norm();
    const double e_fit = (D.col(f) - B * W_fit.row(f).transpose()).norm();
    const double e = (D.col(f) - B * W.row(f).transpose()).norm();
    if (e_fit <= (1 + slack) * e0) {
      EXPECT_EQ(W.row(f), W_fit.row(f)) << "frame " << f;
      continue;
    }
    ++limited;
    // On the segment, and exactly at the limit.
    const Eigen::RowVectorXd step = W_fit.row(f) - W_anchor.row(f);
    const double t = (W.row(f) - W_anchor.row(f)).dot(step) / step.squaredNorm();
    EXPECT_GE(t, 0.0);
    EXPECT_LT(t, 1.0);
    EXPECT_NEAR((W.row(f) - (W_anchor.row(f) + t * step)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(e, (1 + slack) * e0, 1e-10) << "frame " << f;
  }
  EXPECT_GT(limited, 0);
  EXPECT_EQ(limit_marker_error(B, D, W_anchor, W_fit, std::numeric_limits<double>::infinity()),
            W_fit);
  EXPECT_THROW(limit_marker_error(B, D, W_anchor, W_fit, -1), InputError);
  EXPECT_THROW(limit_marker_error(B, D, W_anchor.topRows(3), W_fit, slack), InputError);
}

TEST(Supplemental, ClustersByDirectionAndPicksTheLargestMember) {
  // Three directions, a few scaled copies each (with noise), plus a zero column.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  Eigen::MatrixXd dirs = Eigen::MatrixXd::Identity(6, 3);
  std::vector<double> scale = {1, 3, 2, 0.5, 4, 1, 2, 5, 0.2};
  Eigen::MatrixXd R(6, 10);
  for (int i = 0; i < 9; ++i) {
    R.col(i) = scale[static_cast<size_t>(i)] * dirs.col(i % 3);
    for (int r = 0; r < 6; ++r) R(r, i) += noise(rng);
  }
  R.col(9).setZero();
  const std::vector<int> picks = cluster_representatives(R, 3);
  // Group of direction 0: columns 0, 3, 6 (scales 1, 0.5, 2) → 6; direction 1: 1, 4, 7 → 7;
  // direction 2: 2, 5, 8 → 2. Sorted by decreasing norm.
  EXPECT_EQ(picks, (std::vector<int>{7, 2, 6}));
  EXPECT_EQ(cluster_representatives(R, 1), (std::vector<int>{7}));
  EXPECT_EQ(cluster_representatives(R, 50).size(), 9u);  // never the zero column
  EXPECT_TRUE(cluster_representatives(R, 0).empty());
}

TEST(SurfaceCorrespondence, ClosestPointsMatchBruteForce) {
  Mesh surface = testing::grid_mesh(10, 10, 0.1);
  for (int v = 0; v < surface.num_vertices(); ++v)
    surface.V(v, 2) = 0.2 * std::sin(3 * surface.V(v, 0)) * std::cos(2 * surface.V(v, 1));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  Positions Q(200, 3);
  for (int q = 0; q < 200; ++q) Q.row(q) << u(rng), u(rng), 0.5 * u(rng);
  const SurfaceCorrespondence c = closest_point_correspondence(Q, surface);
  const Positions on_surface = c.interpolate(surface.V);
  // Brute force over a dense sampling of every triangle gives an upper bound on the distance.
  const Triangles T = surface.triangulate();
  for (int q = 0; q < 200; ++q) {
    EXPECT_NEAR((on_surface.row(q) - Q.row(q)).norm(), c.distance[q], 1e-12);
    EXPECT_GE(c.barycentric.row(q).minCoeff(), 0.0);
    EXPECT_NEAR(c.barycentric.row(q).sum(), 1.0, 1e-12);
    double best = 1e9;
    for (int t = 0; t < T.rows(); ++t)
      for (int i = 0; i <= 12; ++i)
        for (int j = 0; i + j <= 12; ++j) {
          const Eigen::RowVector3d p = (i * surface.V.row(T(t, 0)) + j * surface.V.row(T(t, 1)) +
                                        (12 - i - j) * surface.V.row(T(t, 2))) /
                                       12.0;
          best = std::min(best, (p - Q.row(q)).norm());
        }
    EXPECT_LE(c.distance[q], best + 1e-12) << "query " << q;
  }
  // Points on the surface map onto themselves.
  const SurfaceCorrespondence self = closest_point_correspondence(surface.V, surface);
  EXPECT_LT(self.distance.maxCoeff(), 1e-12);
  EXPECT_LT((self.interpolate(surface.V) - surface.V).cwiseAbs().maxCoeff(), 1e-12);
  Mesh empty;
  EXPECT_INPUT_ERROR(closest_point_correspondence(Q, empty), "no triangles");
}

TEST(SurfaceCorrespondence, IdentityWhereTopologyMatches) {
  const Mesh a = testing::grid_mesh(3, 3), b = testing::grid_mesh(3, 3, 2.0);
  const SurfaceCorrespondence c = correspond_surfaces(b.V, a, b);
  Positions values = Positions::Random(a.num_vertices(), 3);
  EXPECT_EQ(c.interpolate(values), values);
  const Mesh tri = testing::grid_mesh(3, 3, 2.0, false);  // same vertices, other faces
  const SurfaceCorrespondence d = correspond_surfaces(tri.V, a, tri);
  EXPECT_LT((d.interpolate(tri.V) - tri.V).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Supplemental, DenseResidualOnExpressionDeltas) {
  const SurfaceCorrespondence id = identity_correspondence(3);
  Positions source_delta = Positions::Zero(3, 3), predicted = Positions::Zero(3, 3);
  source_delta.row(1) << 1, 1, 1;
  predicted.row(1) << 0.25, 0, 1;
  predicted.row(2) << 0, 2, 0;
  const Positions r = dense_expression_residual(id, source_delta, predicted, {1, 2});
  EXPECT_EQ(r.row(0), Eigen::RowVector3d(0.75, 1, 0));
  EXPECT_EQ(r.row(1), Eigen::RowVector3d(0, -2, 0));
}

// A residual measured on the deformed target comes back as a target shape whose warped twin
// reproduces it at the constrained vertices.
TEST(Supplemental, SculptedShapeReproducesTheResidualThroughTheWarp) {
  Mesh rest = testing::grid_mesh(12, 12, 1.0 / 6);
  for (int v = 0; v < rest.num_vertices(); ++v)
    rest.V(v, 2) = 0.3 * (1 - 0.5 * rest.V.row(v).head<2>().squaredNorm());
  std::vector<int> markers;
  for (int j = 0; j <= 12; j += 3)
    for (int i = 0; i <= 12; i += 3) markers.push_back(j * 13 + i);
  Positions from(static_cast<Eigen::Index>(markers.size()), 3), to(from.rows(), 3);
  for (size_t i = 0; i < markers.size(); ++i) {
    const Eigen::RowVector3d p = rest.V.row(markers[i]);
    from.row(static_cast<Eigen::Index>(i)) = p;
    to.row(static_cast<Eigen::Index>(i)) << 1.2 * p.x() + 0.1 * p.y() * p.y(), 0.9 * p.y(),
        1.1 * p.z();
  }
  const TpsWarp warp = fit_tps(from, to);
  const TpsWarp swapped = fit_swapped_tps(warp);
  std::vector<int> region, constrained;
  for (int v = 0; v < rest.num_vertices(); ++v)
    if (rest.V(v, 1) > 0) region.push_back(v);
  for (int m : markers)
    if (rest.V(m, 1) > 0) constrained.push_back(m);
  const RegionSculptor s = make_region_sculptor(rest, 0, region, constrained, {});
  Positions residual(static_cast<Eigen::Index>(constrained.size()), 3);
  for (Eigen::Index i = 0; i < residual.rows(); ++i) residual.row(i) << 0.01 * i, -0.02, 0.05;
  const Positions delta = sculpt_supplemental_delta(s, warp, swapped, residual);
  const Positions warped_neutral = apply_tps(warp, rest.V);
  const Positions twin = warp_delta(warp, rest.V, warped_neutral, delta);
  for (size_t i = 0; i < constrained.size(); ++i)
    EXPECT_LT((twin.row(constrained[i]) - residual.row(static_cast<Eigen::Index>(i))).norm(), 1e-9);
  // Zero far outside the region, and the twin keeps exact zeros.
  for (int v = 0; v < rest.num_vertices(); ++v) {
    if (rest.V(v, 1) < -0.4) {
      EXPECT_EQ(delta.row(v).squaredNorm(), 0.0);
      EXPECT_EQ(twin.row(v).squaredNorm(), 0.0);
    }
  }
}

}  // namespace
}  // namespace fg
