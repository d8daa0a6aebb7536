#include "core/spacetime_admm.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <random>

#include "core/error.hpp"
#include "core/spacetime_lsq.hpp"

namespace fg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// s₂ D₂ᵀD₂ by its diagonals (#F each).
Pentadiagonal second_difference_penalty(Eigen::Index F, double s2) {
  Pentadiagonal T{VectorXd::Zero(F), VectorXd::Zero(F), VectorXd::Zero(F)};
  for (Eigen::Index r = 1; r + 1 < F; ++r) {
    T.main[r - 1] += s2, T.main[r] += 4 * s2, T.main[r + 1] += s2;
    T.first[r] -= 2 * s2, T.first[r + 1] -= 2 * s2;
    T.second[r + 1] += s2;
  }
  return T;
}

struct Case {
  MatrixXd H, G, lower, upper;
  VectorXd c;
};

Case random_case(Eigen::Index K, Eigen::Index F, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  MatrixXd B(3 * K, K);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = normal(rng);
  Case c;
  c.H = B.transpose() * B + 1e-3 * MatrixXd::Identity(K, K);
  c.G.resize(K, F);
  VectorXd w = VectorXd::Constant(K, 0.4);
  for (Eigen::Index f = 0; f < F; ++f) {
    for (Eigen::Index k = 0; k < K; ++k) w[k] += 0.1 * normal(rng);
    c.G.col(f) = c.H * w;
  }
  c.lower = MatrixXd::Zero(K, F);
  c.upper = MatrixXd::Ones(K, F);
  c.c = VectorXd::LinSpaced(K, 0.5, 2.0);
  return c;
}

TEST(SpacetimeAdmm, ApproachesTheExactMinimiserInsideTheBounds) {
  const Case c = random_case(5, 400, 1);
  const Pentadiagonal T = second_difference_penalty(400, 20.0);
  SpacetimeAdmmOptions o;
  o.tolerance = 1e-7;
  o.max_iterations = 20000;
  const SpacetimeAdmmResult r =
      solve_spacetime_admm(c.H, c.c, T, c.G, c.lower, c.upper, MatrixXd::Zero(5, 400), o);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE((r.W.array() >= 0.0).all() && (r.W.array() <= 1.0).all());
  SpacetimeProblem p{c.H, c.G, c.lower, c.upper, c.c, MatrixXd(), 0.0};
  SpacetimeOptions exact;
  exact.second_difference = 20.0;
  exact.admm = false;
  const SpacetimeResult e = solve_spacetime_lsq(p, exact);
  ASSERT_TRUE(e.converged);
  EXPECT_GT((e.W.array() == 0.0).count() + (e.W.array() == 1.0).count(), 100);  // bounds active
  EXPECT_LE((r.W - e.W).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(SpacetimeAdmm, SameAnswerOnAnyNumberOfThreads) {
  const Case c = random_case(4, 1000, 2);  // several chunks of frames
  const Pentadiagonal T = second_difference_penalty(1000, 10.0);
  const SpacetimeAdmmOptions o;
  const MatrixXd warm = MatrixXd::Constant(4, 1000, 0.5);
  const SpacetimeAdmmResult a = solve_spacetime_admm(c.H, c.c, T, c.G, c.lower, c.upper, warm, o);
  SpacetimeAdmmResult b;
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    b = solve_spacetime_admm(c.H, c.c, T, c.G, c.lower, c.upper, warm, o);
  }
  EXPECT_EQ(a.W, b.W);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(SpacetimeAdmm, BadInputIsAnInputError) {
  Case c = random_case(3, 20, 3);
  const Pentadiagonal T = second_difference_penalty(20, 1.0);
  const MatrixXd warm = MatrixXd::Zero(3, 20);
  c.c[1] = 0.0;
  EXPECT_THROW(solve_spacetime_admm(c.H, c.c, T, c.G, c.lower, c.upper, warm, {}), InputError);
  c.c[1] = 1.0;
  EXPECT_THROW(solve_spacetime_admm(c.H, c.c, second_difference_penalty(19, 1.0), c.G, c.lower,
                                    c.upper, warm, {}),
               InputError);
  EXPECT_THROW(solve_spacetime_admm(c.H, c.c, T, c.G, c.lower, c.upper, MatrixXd::Zero(3, 19), {}),
               InputError);
}

}  // namespace
}  // namespace fg
