#include "core/marker_validation.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/error.hpp"

namespace fg {
namespace {

TEST(MarkerFolds, EveryRegionIsSpreadOverEveryFold) {
  const std::vector<std::vector<int>> regions = {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9},
                                                 {10, 11, 12, 13, 14}};
  const std::vector<int> folds = marker_folds(16, regions, 5);
  ASSERT_EQ(folds.size(), 16u);
  for (const std::vector<int>& region : regions) {
    std::set<int> seen;
    for (int mk : region) seen.insert(folds[static_cast<size_t>(mk)]);
    EXPECT_EQ(seen.size(), 5u);
  }
  EXPECT_EQ(folds[15], 0) << "a marker in no region is in fold 0";
  EXPECT_THROW(marker_folds(16, regions, 1), InputError);
}

TEST(MarkerFolds, BlocksAreRunsAlongTheRegion) {
  // Ten markers on a line, listed out of order: each fold must be two neighbours.
  const std::vector<int> order = {7, 2, 9, 0, 4, 1, 8, 3, 6, 5};
  Eigen::MatrixXd points(10, 3);
  for (int i = 0; i < 10; ++i) points.row(i) << 0.1 * i, 0.5 + 0.02 * i, 1.0;
  const std::vector<int> folds = blocked_marker_folds(points, {order}, 5);
  for (int i = 0; i < 10; i += 2)
    EXPECT_EQ(folds[static_cast<size_t>(i)], folds[static_cast<size_t>(i + 1)]) << i;
  std::set<int> seen(folds.begin(), folds.end());
  EXPECT_EQ(seen.size(), 5u);
}

// Data made by three shapes; the validation starts from two of them.
struct ThreeShapes {
  Eigen::MatrixXd B_true, D, observed;
  std::vector<int> folds;
  ThreeShapes() {
    const int M = 20, F = 30;
    std::mt19937 random(7);
    std::normal_distribution<double> normal;
    B_true.resize(3 * M, 3);
    for (Eigen::Index i = 0; i < B_true.size(); ++i) B_true.data()[i] = normal(random);
    Eigen::MatrixXd W(3, F);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = uniform(random);
    D = B_true * W;
    for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] += 0.01 * normal(random);
    observed = Eigen::MatrixXd::Ones(M, F);
    std::vector<int> all(M);
    for (int i = 0; i < M; ++i) all[static_cast<size_t>(i)] = i;
    folds = marker_folds(M, {all}, 5);
  }
};

ShapeRelations default_relations(int shapes) {  // [0, 1], no relation
  std::vector<std::string> names;
  for (int k = 0; k < shapes; ++k) names.push_back("shape" + std::to_string(k));
  return resolve_shape_relations(RigDescription{}, names);
}

TEST(MarkerCrossValidation, TheMissingShapeLowersTheHeldOutErrorAndAZeroOneChangesNothing) {
  const ThreeShapes s;
  MarkerCrossValidation v(s.D, s.observed, s.folds, s.B_true.leftCols(2), default_relations(2), {});
  ASSERT_EQ(v.folds(), 5);
  const double before = v.error();
  ASSERT_GT(before, 0);

  const std::vector<Eigen::VectorXd> zero(5, Eigen::VectorXd::Zero(s.D.rows()));
  EXPECT_DOUBLE_EQ(v.error_with(zero, default_relations(3)), before);

  const std::vector<Eigen::VectorXd> truth(5, s.B_true.col(2));
  const double with_truth = v.error_with(truth, default_relations(3));
  EXPECT_LT(with_truth, 0.01 * before);
  v.add(v.trial(truth, default_relations(3)));
  EXPECT_DOUBLE_EQ(v.error(), with_truth);
  // The residual of a fold's solve is then noise alone.
  EXPECT_LT(v.residual(0, 3).norm(), 0.2);
  EXPECT_THROW(v.error_with(truth, default_relations(3)), InputError) << "a fourth shape needs 4";
}

TEST(MarkerCrossValidation, ACandidateFittedToOneFoldsKeptMarkersIsJudgedAtItsHeldOutOnes) {
  // A column that copies frame 0's residual at the kept markers and is 0 at the held-out ones
  // fits what the fold saw and predicts nothing where it is measured: no gain there.
  const ThreeShapes s;
  MarkerCrossValidation v(s.D, s.observed, s.folds, s.B_true.leftCols(2), default_relations(2), {});
  std::vector<Eigen::VectorXd> overfit;
  for (int k = 0; k < v.folds(); ++k) {
    Eigen::VectorXd column = v.residual(k, 0);
    for (int mk = 0; mk < 20; ++mk)
      if (v.held_out(mk, k)) column.segment(3 * mk, 3).setZero();
    overfit.push_back(column);
  }
  const std::vector<Eigen::VectorXd> truth(5, s.B_true.col(2));
  EXPECT_GT(v.error_with(overfit, default_relations(3)),
            10 * v.error_with(truth, default_relations(3)));
}

}  // namespace
}  // namespace fg
