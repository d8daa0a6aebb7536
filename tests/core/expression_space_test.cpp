#include "core/expression_space.hpp"

#include <gtest/gtest.h>

#include "tests/support/temp_folder.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/error.hpp"

namespace fg {
namespace {

// Unit vector along coordinate `i` of a #D space.
Eigen::RowVectorXd unit(int D, int i) {
  return Eigen::RowVectorXd::Unit(D, i);
}

// Target rows ±3·e0 and ±1·e4 of a 9-dimensional space (3 markers). With the neutral's zero row
// the mean is zero and the variances are 18/4 = 4.5 along e0 and 2/4 = 0.5 along e4.
Eigen::MatrixXd cross_target() {
  Eigen::MatrixXd target(4, 9);
  target << 3 * unit(9, 0), -3 * unit(9, 0), unit(9, 4), -unit(9, 4);
  return target;
}

TEST(ExpressionSpace, VarianceFractionChoosesTheAxes) {
  const Eigen::MatrixXd source = Eigen::MatrixXd::Zero(1, 9);
  const RegionExpressionSpace one = compare_expression_space(cross_target(), source, {0.9});
  ASSERT_EQ(one.num_axes(), 1);
  EXPECT_NEAR(one.variance[0], 4.5, 1e-12);
  EXPECT_NEAR(one.total_variance, 5.0, 1e-12);
  EXPECT_NEAR(one.variance_fraction_kept, 0.9, 1e-12);
  EXPECT_NEAR(one.axes(0, 0), 1.0, 1e-12) << "sign convention: largest component positive";

  const RegionExpressionSpace two = compare_expression_space(cross_target(), source, {0.95});
  ASSERT_EQ(two.num_axes(), 2);
  EXPECT_NEAR(two.axes(4, 1), 1.0, 1e-12);
  EXPECT_NEAR(two.variance_fraction_kept, 1.0, 1e-12);
  EXPECT_EQ(compare_expression_space(cross_target(), source, {1.0}).num_axes(), 2);
}

TEST(ExpressionSpace, MatchesTheCovarianceEigenvaluesOfCentredData) {
  // Random shapes in a 5-dimensional subspace of 30 dimensions, fewer shapes (12) than
  // dimensions; checked against an eigen-decomposition of the covariance, a different method.
  std::mt19937 random(11);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd basis(5, 30), weights(12, 5);
  for (int i = 0; i < basis.size(); ++i) basis.data()[i] = normal(random);
  for (int i = 0; i < weights.size(); ++i) weights.data()[i] = normal(random);
  const Eigen::MatrixXd target = weights * basis;
  const Eigen::MatrixXd source = Eigen::MatrixXd::Random(7, 30);
  const RegionExpressionSpace space = compare_expression_space(target, source, {1.0});
  ASSERT_EQ(space.num_axes(), 5);

  Eigen::MatrixXd rows(13, 30);
  rows << Eigen::RowVectorXd::Zero(30), target;
  const Eigen::RowVectorXd mean = rows.colwise().mean();
  EXPECT_LT((space.mean.transpose() - mean).norm(), 1e-12);
  const Eigen::MatrixXd centred = rows.rowwise() - mean;
  const Eigen::MatrixXd covariance = centred.transpose() * centred / 12.0;
  // Singular values of a symmetric PSD matrix are its eigenvalues, largest first (a square matrix
  // needs no QR preconditioner).
  const Eigen::JacobiSVD<Eigen::MatrixXd, Eigen::NoQRPreconditioner> eigen(covariance);
  for (int a = 0; a < 5; ++a)
    EXPECT_NEAR(space.variance[a], eigen.singularValues()[a], 1e-10 * eigen.singularValues()[0]);
  EXPECT_LT(eigen.singularValues()[5], 1e-10 * eigen.singularValues()[0]);
  EXPECT_LT((space.axes.transpose() * space.axes - Eigen::MatrixXd::Identity(5, 5)).norm(), 1e-12);
  // Centred on the target mean: target projections average to zero and reconstruct exactly.
  EXPECT_LT(space.target_projections.colwise().mean().norm(), 1e-12);
  EXPECT_LT((space.target_projections * space.axes.transpose() - centred).norm(), 1e-10);
  // Source projections and residuals are (s − mean)·axes and the remainder.
  const Eigen::MatrixXd source_centred = source.rowwise() - mean;
  EXPECT_LT((space.source_projections - source_centred * space.axes).norm(), 1e-12);
  EXPECT_NEAR(
      space.source_residual[3],
      (source_centred.row(3) - space.source_projections.row(3) * space.axes.transpose()).norm(),
      1e-12);
}

TEST(ExpressionSpace, FlagsOnlyThePerAxisExtremesOutsideTheTargetRange) {
  Eigen::MatrixXd source(6, 9);
  source << 1 * unit(9, 0),                // 0 inside
      4 * unit(9, 0),                      // 1 above the max on axis 0, but not the extreme
      5 * unit(9, 0) + 2 * unit(9, 4),     // 2 the axis-0 max (5 > 3) and axis-1 max (2 > 1)
      -0.5 * unit(9, 4),                   // 3 inside
      -2 * unit(9, 0) - 1.5 * unit(9, 4),  // 4 the axis-1 min (−1.5 < −1); axis 0 inside
      -3 * unit(9, 0);                     // 5 the axis-0 min, equal to the target's: not out
  const RegionExpressionSpace space = compare_expression_space(cross_target(), source, {1.0});
  ASSERT_EQ(space.num_axes(), 2);
  EXPECT_NEAR(space.target_max[0], 3, 1e-12);
  EXPECT_NEAR(space.target_min[1], -1, 1e-12);
  ASSERT_EQ(space.problematic.size(), 2u);
  EXPECT_EQ(space.problematic[0].frame, 2);  // found first: axis 0 max
  ASSERT_EQ(space.problematic[0].reasons.size(), 2u) << "deduplicated with both reasons";
  EXPECT_EQ(space.problematic[0].reasons[0].axis, 0);
  EXPECT_TRUE(space.problematic[0].reasons[0].above);
  EXPECT_NEAR(space.problematic[0].reasons[0].value, 5, 1e-12);
  EXPECT_NEAR(space.problematic[0].reasons[0].limit, 3, 1e-12);
  EXPECT_EQ(space.problematic[0].reasons[1].axis, 1);
  EXPECT_TRUE(space.problematic[0].reasons[1].above);
  EXPECT_EQ(space.problematic[1].frame, 4);
  ASSERT_EQ(space.problematic[1].reasons.size(), 1u);
  EXPECT_FALSE(space.problematic[1].reasons[0].above);
  EXPECT_NEAR(space.problematic[1].reasons[0].value, -1.5, 1e-12);
  const std::vector<bool> expected{false, false, true, false, true, false};
  EXPECT_EQ(space.is_problematic, expected);
}

TEST(ExpressionSpace, RelativeExcursionIsMeasuredFromTheNeutral) {
  Eigen::MatrixXd source(2, 9);
  source << 5 * unit(9, 0) + 2 * unit(9, 4),  // out on axes 0 and 1
      3.3 * unit(9, 0);                       // inside: the axis-0 max is frame 0's
  const RegionExpressionSpace space = compare_expression_space(cross_target(), source, {1.0});
  ASSERT_EQ(space.problematic.size(), 1u);
  const ProblematicFrame& p = space.problematic[0];
  ASSERT_EQ(p.reasons.size(), 2u);
  double expected = 0;
  for (const AxisExcursion& e : p.reasons) {
    const double reach = std::abs(e.limit - space.target_projections(0, e.axis));
    EXPECT_NEAR(relative_excursion(space, e), std::abs(e.value - e.limit) / reach, 1e-12);
    expected = std::max(expected, std::abs(e.value - e.limit) / reach);
  }
  EXPECT_NEAR(relative_excursion(space, p), expected, 1e-12);
  // An extreme at the neutral itself: the source goes where no target shape goes.
  AxisExcursion at_neutral = p.reasons[0];
  at_neutral.limit = space.target_projections(0, at_neutral.axis);
  EXPECT_TRUE(std::isinf(relative_excursion(space, at_neutral)));
  at_neutral.axis = space.num_axes();
  EXPECT_THROW(relative_excursion(space, at_neutral), InputError);
}

TEST(ExpressionSpace, SourceEqualToTargetShapesIsNotProblematic) {
  std::mt19937 random(5);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd target(20, 45);
  for (int i = 0; i < target.size(); ++i) target.data()[i] = normal(random);
  Eigen::MatrixXd source(21, 45);
  source << Eigen::RowVectorXd::Zero(45), target;
  const RegionExpressionSpace space = compare_expression_space(target, source);
  EXPECT_GT(space.num_axes(), 0);
  EXPECT_GE(space.variance_fraction_kept, 0.95);
  EXPECT_TRUE(space.problematic.empty());
}

TEST(ExpressionSpace, AllZeroAndEmptyTargetsGiveNoAxes) {
  Eigen::MatrixXd source(2, 6);
  source << 1, 0, 0, 0, 0, 0, 0, 3, 0, 4, 0, 0;
  for (const Eigen::MatrixXd& target :
       {Eigen::MatrixXd(Eigen::MatrixXd::Zero(5, 6)), Eigen::MatrixXd(0, 6)}) {
    const RegionExpressionSpace space = compare_expression_space(target, source);
    EXPECT_EQ(space.num_axes(), 0);
    EXPECT_EQ(space.source_projections.rows(), 2);
    EXPECT_EQ(space.total_variance, 0.0);
    EXPECT_TRUE(space.problematic.empty());
    EXPECT_TRUE(space.axes.allFinite());
    EXPECT_NEAR(space.source_residual[1], 5.0, 1e-12);
  }
}

TEST(ExpressionSpace, NoSourceFramesIsValid) {
  const RegionExpressionSpace space =
      compare_expression_space(cross_target(), Eigen::MatrixXd(0, 9));
  EXPECT_EQ(space.num_axes(), 2);  // 0.9 of the variance on the first axis < 0.95
  EXPECT_EQ(space.source_projections.rows(), 0);
  EXPECT_EQ(space.source_residual.size(), 0);
  EXPECT_TRUE(space.problematic.empty());
  EXPECT_TRUE(space.is_problematic.empty());
}

TEST(ExpressionSpace, BadInputsNameTheParameter) {
  const Eigen::MatrixXd target = cross_target(), source = Eigen::MatrixXd::Zero(2, 9);
  for (const double kept : {0.0, -0.1, 1.5, std::nan("")})
    EXPECT_INPUT_ERROR(compare_expression_space(target, source, {kept}), "variance_kept");
  EXPECT_INPUT_ERROR(compare_expression_space(target, Eigen::MatrixXd::Zero(2, 6)), "source_data");
  EXPECT_INPUT_ERROR(compare_expression_space(Eigen::MatrixXd(3, 0), Eigen::MatrixXd(1, 0)),
                     "target_data");
  Eigen::MatrixXd bad = source;
  bad(1, 2) = INFINITY;
  EXPECT_INPUT_ERROR(compare_expression_space(target, bad), "source_data(1,2)");
}

TEST(ExpressionSpace, MarkerDeltaMatricesInterleaveXyzPerMarker) {
  Rig rig;
  rig.neutral.V = Positions::Zero(4, 3);
  rig.shape_names = {"a", "b"};
  Positions a = Positions::Zero(4, 3), b = Positions::Zero(4, 3);
  a.row(2) << 1, 2, 3;
  b.row(0) << 4, 5, 6;
  rig.deltas = {a, b};
  const Eigen::MatrixXd shapes = shape_marker_deltas(rig, {2, 0});
  Eigen::MatrixXd expected(2, 6);
  expected << 1, 2, 3, 0, 0, 0, 0, 0, 0, 4, 5, 6;
  EXPECT_EQ(shapes, expected);

  Positions neutral = Positions::Ones(4, 3), frame = Positions::Ones(4, 3);
  frame.row(3) << 2, 3, 4;
  Eigen::MatrixXd expected_frame(1, 3);
  expected_frame << 1, 2, 3;
  EXPECT_EQ(frame_marker_deltas({frame}, neutral, {3}), expected_frame);
  EXPECT_INPUT_ERROR(shape_marker_deltas(rig, {4}), "vertices[0]");
  EXPECT_INPUT_ERROR(frame_marker_deltas({frame}, neutral, {1, -1}), "rows[1]");
}

}  // namespace
}  // namespace fg
