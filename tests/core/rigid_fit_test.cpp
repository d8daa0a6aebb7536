#include "core/rigid_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/error.hpp"

namespace {

fg::Positions random_points(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  fg::Positions P(n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) P(i, a) = scale * uniform(rng);
  return P;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

TEST(RigidFit, RecoversAKnownMotion) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    fg::RigidTransform truth;
    truth.rotation = random_rotation(rng);
    truth.translation = random_points(1, rng, 5.0).row(0);
    const fg::Positions from = random_points(10, rng, 3.0);
    const fg::RigidTransform fit = fg::fit_rigid(from, truth.apply(from));
    EXPECT_LT((fit.rotation - truth.rotation).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((fit.translation - truth.translation).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_DOUBLE_EQ(fit.scale, 1.0);
    EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
    EXPECT_LT((fit.inverse().apply(fit.apply(from)) - from).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(RigidFit, FitsScaleOnlyWhenAsked) {
  std::mt19937 rng(2);
  fg::RigidTransform truth;
  truth.rotation = random_rotation(rng);
  truth.translation = Eigen::RowVector3d(1, 2, 3);
  truth.scale = 1.15;
  const fg::Positions from = random_points(12, rng, 2.0);
  const fg::Positions to = truth.apply(from);
  const fg::RigidTransform scaled = fg::fit_rigid(from, to, {true});
  EXPECT_NEAR(scaled.scale, 1.15, 1e-12);
  EXPECT_LT((scaled.apply(from) - to).cwiseAbs().maxCoeff(), 1e-12);
  const fg::RigidTransform rigid = fg::fit_rigid(from, to);
  EXPECT_DOUBLE_EQ(rigid.scale, 1.0);
  EXPECT_LT((rigid.rotation - truth.rotation).cwiseAbs().maxCoeff(), 1e-12);
}

// A mirrored target would be fitted best by a reflection; Kabsch must still return det = +1.
TEST(RigidFit, NeverReturnsAReflection) {
  std::mt19937 rng(3);
  const fg::Positions from = random_points(15, rng);
  fg::Positions mirrored = from;
  mirrored.col(0) *= -1.0;
  const fg::RigidTransform fit = fg::fit_rigid(from, mirrored);
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((fit.rotation * fit.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // It is the best proper rotation: no random rotation about the centroids does better.
  const auto cost = [&](const fg::RigidTransform& T) {
    return (T.apply(from) - mirrored).squaredNorm();
  };
  for (int trial = 0; trial < 200; ++trial) {
    fg::RigidTransform other;
    other.rotation = random_rotation(rng);
    other.translation =
        mirrored.colwise().mean() - from.colwise().mean() * other.rotation.transpose();
    EXPECT_GE(cost(other), cost(fit) - 1e-12);
  }
}

TEST(RigidFit, NoisyPointsGiveTheLeastSquaresOptimum) {
  std::mt19937 rng(4);
  const fg::Positions from = random_points(30, rng, 4.0);
  fg::RigidTransform truth;
  truth.rotation = random_rotation(rng);
  const fg::Positions to = truth.apply(from) + 0.05 * random_points(30, rng);
  const fg::RigidTransform fit = fg::fit_rigid(from, to);
  const double best = (fit.apply(from) - to).squaredNorm();
  // Small perturbations of the optimum only increase the cost.
  for (int axis = 0; axis < 3; ++axis) {
    for (double angle : {-1e-3, 1e-3}) {
      fg::RigidTransform nudged = fit;
      nudged.rotation =
          Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix() * fit.rotation;
      nudged.translation =
          to.colwise().mean() - from.colwise().mean() * nudged.rotation.transpose();
      EXPECT_GT((nudged.apply(from) - to).squaredNorm(), best);
    }
  }
}

TEST(RigidFit, RejectsDegenerateInput) {
  std::mt19937 rng(5);
  EXPECT_THROW(fg::fit_rigid(random_points(2, rng), random_points(2, rng)), fg::InputError);
  EXPECT_THROW(fg::fit_rigid(random_points(4, rng), random_points(5, rng)), fg::InputError);
  fg::Positions line(5, 3);
  for (int i = 0; i < 5; ++i) line.row(i) = Eigen::RowVector3d(1, 2, 3) * i;
  try {
    fg::fit_rigid(line, line);
    ADD_FAILURE() << "collinear points accepted";
  } catch (const fg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  const fg::Positions same = fg::Positions::Ones(4, 3);
  EXPECT_THROW(fg::fit_rigid(same, same), fg::InputError);
  fg::Positions nan = random_points(4, rng);
  nan(2, 2) = std::nan("");
  EXPECT_THROW(fg::fit_rigid(nan, random_points(4, rng)), fg::InputError);
}

TEST(RigidFit, RemovesHeadMotionFromFrames) {
  std::mt19937 rng(6);
  const fg::Positions reference = random_points(20, rng, 5.0);
  const std::vector<int> stable = {0, 1, 2, 3, 4, 5};
  std::vector<fg::Positions> frames;
  std::vector<fg::Positions> expressions;
  for (int f = 0; f < 5; ++f) {
    fg::Positions expression = reference;
    // The expression moves the non-stable markers only.
    expression.bottomRows(14) += 0.3 * random_points(14, rng);
    fg::RigidTransform head;
    head.rotation = random_rotation(rng);
    head.translation = random_points(1, rng, 10.0).row(0);
    frames.push_back(head.apply(expression));
    expressions.push_back(expression);
  }
  const std::vector<fg::Positions> stabilised = fg::remove_rigid_motion(frames, reference, stable);
  ASSERT_EQ(stabilised.size(), frames.size());
  for (size_t f = 0; f < frames.size(); ++f)
    EXPECT_LT((stabilised[f] - expressions[f]).cwiseAbs().maxCoeff(), 1e-10) << "frame " << f;

  EXPECT_THROW(fg::remove_rigid_motion(frames, reference, {0, 1, 25}), fg::InputError);
  std::vector<fg::Positions> short_frame = {reference.topRows(10)};
  EXPECT_THROW(fg::remove_rigid_motion(short_frame, reference, stable), fg::InputError);
  std::vector<fg::Positions> degenerate = frames;
  for (int i : stable) degenerate[3].row(i).setZero();
  try {
    fg::remove_rigid_motion(degenerate, reference, stable);
    ADD_FAILURE() << "degenerate frame accepted";
  } catch (const fg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3"), std::string::npos) << e.what();
  }
}

}  // namespace
