#include "core/spacetime_lsq.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/bounded_lsq.hpp"
#include "core/error.hpp"
#include "core/exclusive_lsq.hpp"
#include "core/shape_weights.hpp"

namespace fg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = normal(rng);
  return M;
}

// A noisy random walk of weights through a random basis: B #rows×K, D #rows×F.
struct Shot {
  MatrixXd B, D;
};

Shot random_shot(Eigen::Index rows, Eigen::Index K, Eigen::Index F, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Shot s{random_matrix(rows, K, rng), MatrixXd(rows, F)};
  VectorXd w = VectorXd::Constant(K, 0.3);
  for (Eigen::Index f = 0; f < F; ++f) {
    for (Eigen::Index k = 0; k < K; ++k) w[k] = std::clamp(w[k] + 0.1 * normal(rng), -0.2, 1.2);
    s.D.col(f) = s.B * w + 0.3 * random_matrix(rows, 1, rng);
  }
  return s;
}

SpacetimeProblem problem_of(const Shot& s, double l2) {
  SpacetimeProblem p;
  p.H = s.B.transpose() * s.B;
  p.H.diagonal().array() += l2;
  p.G = s.B.transpose() * s.D;
  p.lower = MatrixXd::Zero(s.B.cols(), s.D.cols());
  p.upper = MatrixXd::Ones(s.B.cols(), s.D.cols());
  p.constant = 0.5 * s.D.squaredNorm();
  return p;
}

// The same problem as one bounded least-squares problem on #K·#F variables: the data rows of
// every frame, then √(s₂·ω_kf)·(second differences) and √s₁·(first differences) rows (ω: #K×#F,
// empty: all 1).
VectorXd stacked_solution(const Shot& s, double l2, double s2, double s1,
                          const MatrixXd& omega = MatrixXd()) {
  const Eigen::Index rows = s.B.rows(), K = s.B.cols(), F = s.D.cols();
  const Eigen::Index smooth_rows = (F - 2) * K + (F - 1) * K;
  MatrixXd A = MatrixXd::Zero(F * rows + smooth_rows, F * K);
  VectorXd b = VectorXd::Zero(A.rows());
  for (Eigen::Index f = 0; f < F; ++f) {
    A.block(f * rows, f * K, rows, K) = s.B;
    b.segment(f * rows, rows) = s.D.col(f);
  }
  Eigen::Index r = F * rows;
  for (Eigen::Index f = 1; f + 1 < F; ++f)
    for (Eigen::Index k = 0; k < K; ++k, ++r) {
      const double root = std::sqrt(s2 * (omega.size() ? omega(k, f) : 1.0));
      A(r, (f - 1) * K + k) = root;
      A(r, f * K + k) = -2 * root;
      A(r, (f + 1) * K + k) = root;
    }
  for (Eigen::Index f = 1; f < F; ++f)
    for (Eigen::Index k = 0; k < K; ++k, ++r) {
      A(r, (f - 1) * K + k) = -std::sqrt(s1);
      A(r, f * K + k) = std::sqrt(s1);
    }
  BoundedLsqOptions o;
  o.l2 = l2;
  return BoundedLsqSolver(A, o).solve(b).w;
}

TEST(SpacetimeLsq, ReachesTheKktToleranceAndMatchesTheStackedProblem) {
  const Shot s = random_shot(15, 6, 40, 3);
  for (const auto& [s2, s1] : {std::pair{5.0, 0.0}, std::pair{20.0, 2.0}, std::pair{0.0, 3.0}}) {
    SpacetimeOptions o;
    o.second_difference = s2;
    o.first_difference = s1;
    const SpacetimeProblem p = problem_of(s, 1e-3);
    const SpacetimeResult r = solve_spacetime_lsq(p, o);
    EXPECT_TRUE(r.converged) << s2 << " " << s1;
    EXPECT_LE(r.kkt_residual, 1e-8);
    EXPECT_LE(r.W.maxCoeff(), 1.0);
    EXPECT_GE(r.W.minCoeff(), 0.0);
    const VectorXd expected = stacked_solution(s, 1e-3, s2, s1);
    const MatrixXd E = Eigen::Map<const MatrixXd>(expected.data(), 6, 40);
    EXPECT_LE((r.W - E).lpNorm<Eigen::Infinity>(), 1e-7) << s2 << " " << s1;
    EXPECT_NEAR(r.objective, spacetime_objective(p, o, r.W), 1e-9 * std::abs(r.objective));
    // Bounds are active somewhere, or the test would not test them.
    EXPECT_GT(((r.W.array() == 0.0) || (r.W.array() == 1.0)).count(), 10);
  }
}

TEST(SpacetimeLsq, PerFrameSmoothingWeightsMatchTheStackedProblem) {
  const Shot s = random_shot(15, 6, 40, 5);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, 2.0);
  SpacetimeProblem p = problem_of(s, 1e-3);
  p.smoothing_weight.resize(6, 40);
  for (Eigen::Index i = 0; i < p.smoothing_weight.size(); ++i)
    p.smoothing_weight.data()[i] = uniform(rng);
  p.smoothing_weight.col(7).setZero();  // a row switched off entirely
  SpacetimeOptions o;
  o.second_difference = 8.0;
  o.first_difference = 0.5;
  const SpacetimeResult r = solve_spacetime_lsq(p, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.kkt_residual, 1e-8);
  const VectorXd expected = stacked_solution(s, 1e-3, 8.0, 0.5, p.smoothing_weight);
  EXPECT_LE((r.W - Eigen::Map<const MatrixXd>(expected.data(), 6, 40)).lpNorm<Eigen::Infinity>(),
            1e-7);
  EXPECT_NEAR(r.objective, spacetime_objective(p, o, r.W), 1e-9 * std::abs(r.objective));
  // Factors of 1 are the unweighted problem.
  SpacetimeProblem ones = problem_of(s, 1e-3);
  const SpacetimeResult plain = solve_spacetime_lsq(ones, o);
  ones.smoothing_weight = MatrixXd::Ones(6, 40);
  EXPECT_LE((solve_spacetime_lsq(ones, o).W - plain.W).lpNorm<Eigen::Infinity>(), 1e-10);
  // The causal mode takes its windows' factors.
  EXPECT_LE(solve_spacetime_causal(p, o, 3).kkt_residual, 1e-8);
  p.smoothing_weight(2, 3) = -1;
  EXPECT_THROW(solve_spacetime_lsq(p, o), InputError);
}

TEST(SpacetimeLsq, WithoutSmoothingItIsThePerFrameSolve) {
  const Shot s = random_shot(12, 5, 10, 4);
  const SpacetimeResult r = solve_spacetime_lsq(problem_of(s, 0.0), {});
  EXPECT_LE(r.kkt_residual, 1e-8);
  const BoundedLsqSolver solver(s.B);
  for (Eigen::Index f = 0; f < 10; ++f)
    EXPECT_LE((r.W.col(f) - solver.solve(s.D.col(f)).w).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(SpacetimeLsq, PerFrameBoundsAndHeldWeights) {
  const Shot s = random_shot(12, 4, 30, 5);
  SpacetimeProblem p = problem_of(s, 1e-3);
  p.upper.row(2).setConstant(1.5);  // a range extension
  p.lower.col(7).setConstant(0.25);
  p.upper.col(7).setConstant(0.25);  // frame 7 held
  SpacetimeOptions o;
  o.second_difference = 10;
  const SpacetimeResult r = solve_spacetime_lsq(p, o);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE((r.W.col(7).array() == 0.25).all());
  EXPECT_TRUE((r.W.array() <= p.upper.array()).all());
  EXPECT_TRUE((r.W.array() >= p.lower.array()).all());
}

TEST(SpacetimeLsq, BitStableAcrossRunsAndWarmStarts) {
  const Shot s = random_shot(15, 6, 60, 6);
  SpacetimeOptions o;
  o.second_difference = 8;
  const SpacetimeProblem p = problem_of(s, 1e-3);
  const SpacetimeResult a = solve_spacetime_lsq(p, o);
  const SpacetimeResult b = solve_spacetime_lsq(p, o);
  EXPECT_EQ(a.W, b.W);
  const MatrixXd warm = MatrixXd::Constant(6, 60, 0.5);
  const SpacetimeResult c = solve_spacetime_lsq(p, o, &warm);
  EXPECT_LE((a.W - c.W).lpNorm<Eigen::Infinity>(), 1e-9);  // the same unique minimiser
}

TEST(SpacetimeLsq, CausalModeSeesOnlyItsLookahead) {
  const Shot s = random_shot(15, 6, 30, 7);
  SpacetimeOptions o;
  o.second_difference = 8;
  const SpacetimeProblem p = problem_of(s, 1e-3);
  for (int lookahead : {0, 3}) {
    const SpacetimeResult r = solve_spacetime_causal(p, o, lookahead);
    EXPECT_LE(r.kkt_residual, 1e-8);
    SpacetimeProblem changed = p;
    const Eigen::Index t = 12;
    changed.G.col(t + lookahead + 1) += VectorXd::Constant(6, 50.0);  // the future
    const SpacetimeResult q = solve_spacetime_causal(changed, o, lookahead);
    EXPECT_EQ(r.W.leftCols(t + 1), q.W.leftCols(t + 1)) << lookahead;
    EXPECT_NE(r.W.col(t + lookahead + 1), q.W.col(t + lookahead + 1));
  }
}

TEST(SpacetimeLsq, BadInputIsAnInputError) {
  const Shot s = random_shot(8, 3, 5, 8);
  SpacetimeProblem p = problem_of(s, 0.0);
  p.lower(1, 1) = 2.0;
  EXPECT_THROW(solve_spacetime_lsq(p, {}), InputError);
  SpacetimeOptions negative;
  negative.second_difference = -1;
  EXPECT_THROW(solve_spacetime_lsq(problem_of(s, 0.0), negative), InputError);
  EXPECT_THROW(solve_spacetime_causal(problem_of(s, 0.0), {}, -1), InputError);
}

// A long shot (2000 frames): the ADMM hand-over and the exact steps alone reach the same
// minimiser, with bounds active, weights held (lower = upper) and uniform or per-shape c.
TEST(SpacetimeLsq, LongShotAdmmMatchesTheExactPath) {
  const Shot s = random_shot(12, 5, 2000, 21);
  SpacetimeProblem p = problem_of(s, 1e-3);
  p.upper.row(3).setConstant(0.6);
  for (Eigen::Index f = 500; f < 520; ++f) p.lower.col(f) = p.upper.col(f) = p.G.col(f) * 0.0;
  p.lower(1, 900) = p.upper(1, 900) = 0.4;
  SpacetimeOptions o;
  o.second_difference = 30;
  o.first_difference = 0.5;
  o.tolerance = 1e-10;
  SpacetimeOptions exact = o;
  exact.admm = false;
  for (const bool per_shape : {false, true}) {
    p.smoothing_scale = per_shape ? VectorXd::LinSpaced(5, 0.5, 2.0) : VectorXd();
    const SpacetimeResult a = solve_spacetime_lsq(p, o);
    const SpacetimeResult e = solve_spacetime_lsq(p, exact);
    EXPECT_TRUE(a.converged && e.converged) << per_shape;
    EXPECT_LE(a.kkt_residual, o.tolerance);
    EXPECT_GT(a.admm_iterations, 0);
    EXPECT_EQ(e.admm_iterations, 0);
    EXPECT_LE((a.W - e.W).lpNorm<Eigen::Infinity>(), 1e-8 * e.W.lpNorm<Eigen::Infinity>());
    EXPECT_TRUE((a.W.array() >= p.lower.array()).all() && (a.W.array() <= p.upper.array()).all());
    EXPECT_TRUE((a.W.middleCols(500, 20).array() == 0.0).all());
    EXPECT_EQ(a.W(1, 900), 0.4);
    EXPECT_GT(((a.W.array() == 0.0) || (a.W.array() == 1.0) || (a.W.array() == 0.6)).count(), 1000);
  }
}

// Per-frame smoothing factors (Ω not uniform) take the exact path whatever `admm` says.
TEST(SpacetimeLsq, NonUniformSmoothingWeightsSkipTheAdmm) {
  const Shot s = random_shot(12, 4, 300, 22);
  SpacetimeProblem p = problem_of(s, 1e-3);
  p.smoothing_weight = MatrixXd::Constant(4, 300, 0.5);
  p.smoothing_weight.middleCols(100, 10).setConstant(0.01);
  SpacetimeOptions o;
  o.second_difference = 20;
  const SpacetimeResult r = solve_spacetime_lsq(p, o);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.admm_iterations, 0);
  o.admm = false;
  EXPECT_EQ(solve_spacetime_lsq(p, o).W, r.W);
}

// The exact optimum with at most one weight > 0 per group, by solving every combination of
// "which member may be positive" (including none) directly.
double brute_force_exclusive(const MatrixXd& B, const VectorXd& d,
                             const std::vector<std::vector<int>>& groups, double l2) {
  const Eigen::Index K = B.cols();
  BoundedLsqOptions o;
  o.l2 = l2;
  const BoundedLsqSolver solver(B, o);
  double best = std::numeric_limits<double>::infinity();
  std::vector<size_t> choice(groups.size(), 0);
  for (;;) {
    VectorXd upper = VectorXd::Ones(K);
    for (size_t g = 0; g < groups.size(); ++g)
      for (size_t m = 0; m < groups[g].size(); ++m)
        if (m != choice[g]) upper[groups[g][m]] = 0.0;
    BoundedLsqState state;
    const BoundedLsqResult r = solver.solve_projected_within(B.transpose() * d, d.squaredNorm(),
                                                             state, nullptr, nullptr, &upper);
    best = std::min(best, r.objective);
    size_t g = 0;
    for (; g < groups.size(); ++g) {
      if (++choice[g] < groups[g].size()) break;
      choice[g] = 0;
    }
    if (g == groups.size()) break;
  }
  return best;
}

TEST(ExclusiveLsq, MatchesBruteForceAndNeverViolates) {
  std::mt19937 rng(11);
  const std::vector<std::vector<int>> groups = {{0, 1}, {2, 3, 4}, {5, 6}, {7, 8}};
  int searched = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const MatrixXd B = random_matrix(14, 10, rng);
    // Data that wants every group member at once.
    const VectorXd d = B * VectorXd::Constant(10, 0.6) + 0.2 * random_matrix(14, 1, rng);
    BoundedLsqOptions o;
    o.l2 = 1e-3;
    const BoundedLsqSolver solver(B, o);
    BoundedLsqState state;
    const ExclusiveResult e = solve_exclusive_frame(solver, B.transpose() * d, d.squaredNorm(),
                                                    groups, state, nullptr, ExclusiveOptions{});
    EXPECT_TRUE(violated_groups(e.result.w, groups).empty());
    EXPECT_TRUE(e.proven_optimal);
    EXPECT_NEAR(e.result.objective, brute_force_exclusive(B, d, groups, 1e-3),
                1e-9 * std::abs(e.result.objective));
    EXPECT_LE(e.relaxed_objective, e.result.objective + 1e-12);
    searched += e.relaxations > 1;
  }
  EXPECT_GT(searched, 20);  // the relaxation did violate the groups
}

TEST(ExclusiveLsq, BeyondTheDepthLimitItStaysExclusiveAndBoundsTheGap) {
  std::mt19937 rng(12);
  const std::vector<std::vector<int>> groups = {{0, 1}, {2, 3}, {4, 5}, {6, 7}};
  const MatrixXd B = random_matrix(14, 8, rng);
  const VectorXd d = B * VectorXd::Constant(8, 0.7);
  const BoundedLsqSolver solver(B);
  BoundedLsqState state;
  ExclusiveOptions shallow;
  shallow.max_branch_depth = 1;
  const ExclusiveResult e = solve_exclusive_frame(solver, B.transpose() * d, d.squaredNorm(),
                                                  groups, state, nullptr, shallow);
  EXPECT_TRUE(violated_groups(e.result.w, groups).empty());
  EXPECT_FALSE(e.proven_optimal);
  const double exact = brute_force_exclusive(B, d, groups, 0.0);
  EXPECT_GE(e.result.objective, exact - 1e-9);
  // The reported bound holds: (f − f*) / f ≤ gap_bound.
  EXPECT_LE((e.result.objective - exact) / e.result.objective, e.gap_bound + 1e-12);
}

TEST(ShapeWeights, ExclusiveSymmetricSmoothSolveStaysExclusiveAndBitStable) {
  const Shot s = random_shot(20, 6, 80, 9);
  ShapeRelations rel;
  rel.lower = VectorXd::Zero(6);
  rel.upper = VectorXd::Ones(6);
  rel.multiplier = VectorXd::Ones(6);
  rel.offset = VectorXd::Zero(6);
  rel.active.assign(6, 1);
  rel.exclusive = {{0, 1}, {2, 3}};
  rel.symmetry = {{4, 5, 1.0}};
  WeightSolveOptions o;
  o.exclusive = true;
  o.symmetry = 0.5;
  o.smoothing = 2.0;
  WeightSolveReport rep;
  const MatrixXd W = solve_shape_weights(s.B, s.D, o, rel, &rep);
  EXPECT_EQ(rep.exclusive_violations, 0);
  EXPECT_LE(rep.kkt_residual, 1e-8);
  EXPECT_GT(rep.relaxations, 80);  // the search ran
  for (Eigen::Index f = 0; f < W.rows(); ++f) {
    EXPECT_FALSE(W(f, 0) > 0 && W(f, 1) > 0) << f;
    EXPECT_FALSE(W(f, 2) > 0 && W(f, 3) > 0) << f;
  }
  EXPECT_EQ(W, solve_shape_weights(s.B, s.D, o, rel));
  // Symmetry pulls the pair together.
  WeightSolveOptions loose = o;
  loose.symmetry = 0;
  const MatrixXd V = solve_shape_weights(s.B, s.D, loose, rel);
  EXPECT_LT((W.col(4) - W.col(5)).norm(), (V.col(4) - V.col(5)).norm());
}

// A step (an eye closing between two frames) through noise: Huber's penalty keeps more of its
// edge than the quadratic one, and still smooths the flat parts. (A second-difference penalty,
// even a linear one, still turns a step into a ramp of a few frames: 0.28 of the step's 0.8
// against 0.36 here.)
TEST(ShapeWeights, RobustSmoothingKeepsAStepThatPlainSmoothingRounds) {
  std::mt19937 rng(21);
  std::normal_distribution<double> normal;
  const Eigen::Index rows = 24, K = 4, F = 120;
  const MatrixXd B = random_matrix(rows, K, rng);
  MatrixXd truth(K, F), D(rows, F);
  for (Eigen::Index f = 0; f < F; ++f) {
    truth.col(f) << (f < 60 ? 0.05 : 0.85), 0.4, 0.3 + 0.1 * std::sin(0.05 * double(f)), 0.5;
    D.col(f) = B * truth.col(f) + 0.05 * random_matrix(rows, 1, rng);
  }
  const ShapeRelations rel = resolve_shape_relations({}, {"a", "b", "c", "d"});
  WeightSolveOptions o;
  o.smoothing = smoothing_for_cutoff(3.0, 60.0);
  WeightSolveReport plain_report, robust_report;
  const MatrixXd plain = solve_shape_weights(B, D, o, rel, &plain_report);
  o.robust_smoothing = true;
  const MatrixXd robust = solve_shape_weights(B, D, o, rel, &robust_report);
  EXPECT_EQ(plain_report.robust_reweights, 0);
  EXPECT_GT(robust_report.robust_reweights, 0);
  EXPECT_LE(robust_report.kkt_residual, 1e-8);
  auto step_error = [&](const MatrixXd& W) {  // frames 55–64 around the step, shape 0
    return (W.col(0).segment(55, 10) - truth.row(0).segment(55, 10).transpose())
        .lpNorm<Eigen::Infinity>();
  };
  EXPECT_LT(step_error(robust), 0.85 * step_error(plain));
  auto jitter = [&](const MatrixXd& W) {  // second differences away from the step
    double sum = 0;
    for (Eigen::Index f = 6; f < 50; ++f)
      sum += (W.row(f - 1) - 2 * W.row(f) + W.row(f + 1)).squaredNorm();
    return std::sqrt(sum);
  };
  const MatrixXd per_frame = solve_shape_weights(B, D, {}, rel);
  EXPECT_LT(jitter(robust), 0.25 * jitter(per_frame));
  EXPECT_EQ(robust, solve_shape_weights(B, D, o, rel));  // bit-stable
  // Live (causal) solves ignore it: the reweighting needs the whole shot.
  o.lookahead = 4;
  WeightSolveReport live;
  solve_shape_weights(B, D, o, rel, &live);
  EXPECT_EQ(live.robust_reweights, 0);
}

// A warm start (e.g. the solve at a nearby cutoff) reaches the same minimiser; a wrong-sized one is
// an InputError, and a per-frame solve ignores it.
TEST(ShapeWeights, AWarmStartReachesTheSameSmoothSolve) {
  std::mt19937 rng(21);
  const Eigen::Index rows = 18, K = 4, F = 90;
  const MatrixXd B = random_matrix(rows, K, rng);
  MatrixXd D(rows, F);
  for (Eigen::Index f = 0; f < F; ++f) {
    const Eigen::Vector4d w(0.5 + 0.4 * std::sin(0.1 * double(f)), 0.2, 0.6, 0.05 * double(f % 3));
    D.col(f) = B * w + 0.05 * random_matrix(rows, 1, rng);
  }
  const ShapeRelations rel = resolve_shape_relations({}, {"a", "b", "c", "d"});
  WeightSolveOptions o;
  o.fps = 60;
  o.smoothing_hz = 8;
  const MatrixXd nearby = solve_shape_weights(B, D, o, rel);
  o.smoothing_hz = 5.66;
  const MatrixXd cold = solve_shape_weights(B, D, o, rel);
  const MatrixXd warm = solve_shape_weights(B, D, o, rel, nullptr, &nearby);
  EXPECT_LT((warm - cold).lpNorm<Eigen::Infinity>(), 1e-8);
  const MatrixXd wrong = nearby.leftCols(K - 1);
  EXPECT_THROW(solve_shape_weights(B, D, o, rel, nullptr, &wrong), InputError);
  o.smoothing_hz = 0;
  EXPECT_EQ(solve_shape_weights(B, D, o, rel, nullptr, &nearby), solve_shape_weights(B, D, o, rel));
}

}  // namespace
}  // namespace fg
