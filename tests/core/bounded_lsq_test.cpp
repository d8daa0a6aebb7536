#include "core/bounded_lsq.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/QR>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = normal(rng);
  return M;
}

VectorXd random_vector(int n, std::mt19937& rng, double scale = 1.0) {
  return random_matrix(n, 1, rng).col(0) * scale;
}

// ‖projected gradient‖∞ of the full objective, computed from B itself (not from the solver's
// Gram matrix), relative to ‖Bᵀd‖.
double relative_kkt(const fg::BoundedLsqSolver& solver, const VectorXd& w, const VectorXd& d,
                    const VectorXd* prior = nullptr, const VectorXd* previous = nullptr) {
  const fg::BoundedLsqOptions& o = solver.options();
  const MatrixXd& B = solver.matrix();
  VectorXd gradient = B.transpose() * (B * w - d);
  if (o.l2 > 0) gradient += o.l2 * (prior ? VectorXd(w - *prior) : w);
  if (o.temporal > 0 && previous) gradient += o.temporal * (w - *previous);
  gradient.array() += o.l1;
  double worst = 0;
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const double lo = o.lower_bounds.size() ? o.lower_bounds[k] : o.lower;
    const double hi = o.upper_bounds.size() ? o.upper_bounds[k] : o.upper;
    EXPECT_GE(w[k], lo) << "variable " << k;
    EXPECT_LE(w[k], hi) << "variable " << k;
    double g = gradient[k];
    if (w[k] <= lo) g = std::min(g, 0.0);
    if (w[k] >= hi) g = std::max(g, 0.0);
    worst = std::max(worst, std::abs(g));
  }
  return worst / (B.transpose() * d).norm();
}

// The exact optimum of a small problem by enumerating every active set (3^K of them).
VectorXd brute_force(const MatrixXd& B, const VectorXd& d, double lo, double hi, double l2) {
  const int K = static_cast<int>(B.cols());
  MatrixXd H = B.transpose() * B;
  H.diagonal().array() += l2;
  const VectorXd g = B.transpose() * d;
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_w;
  int combos = 1;
  for (int k = 0; k < K; ++k) combos *= 3;
  for (int c = 0; c < combos; ++c) {
    VectorXd w(K);
    std::vector<int> free;
    for (int k = 0, code = c; k < K; ++k, code /= 3) {
      if (code % 3 == 0) w[k] = lo;
      if (code % 3 == 1) w[k] = hi;
      if (code % 3 == 2) free.push_back(k), w[k] = 0;
    }
    if (!free.empty()) {
      const int n = static_cast<int>(free.size());
      MatrixXd Hff(n, n);
      VectorXd rhs(n);
      const VectorXd Hw = H * w;
      for (int i = 0; i < n; ++i) {
        rhs[i] = g[free[i]] - Hw[free[i]];
        for (int j = 0; j < n; ++j) Hff(i, j) = H(free[i], free[j]);
      }
      const VectorXd x = Hff.colPivHouseholderQr().solve(rhs);
      bool inside = true;
      for (int i = 0; i < n; ++i) inside = inside && x[i] >= lo && x[i] <= hi;
      if (!inside) continue;
      for (int i = 0; i < n; ++i) w[free[i]] = x[i];
    }
    const double f = 0.5 * w.dot(H * w) - g.dot(w);
    if (f < best) best = f, best_w = w;
  }
  return best_w;
}

TEST(BoundedLsq, MatchesEnumerationOfAllActiveSets) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const MatrixXd B = random_matrix(12, 6, rng);
    const VectorXd d = random_vector(12, rng, 2.0);
    const fg::BoundedLsqSolver solver(B);
    const fg::BoundedLsqResult r = solver.solve(d);
    ASSERT_TRUE(r.converged);
    const VectorXd exact = brute_force(B, d, 0.0, 1.0, 0.0);
    EXPECT_LT((r.w - exact).lpNorm<Eigen::Infinity>(), 1e-10) << "trial " << trial;
  }
}

TEST(BoundedLsq, KktOnRandomWellConditionedProblems) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 8; ++trial) {
    const MatrixXd B = random_matrix(204, 53, rng);
    const VectorXd d =
        B * (random_vector(53, rng, 0.7).array() + 0.3).matrix() + random_vector(204, rng, 0.5);
    const fg::BoundedLsqSolver solver(B);
    const fg::BoundedLsqResult r = solver.solve(d);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(relative_kkt(solver, r.w, d), 1e-9) << "trial " << trial;
    EXPECT_NEAR(r.objective, solver.objective(r.w, d), 1e-12 * (1 + r.objective));
  }
}

TEST(BoundedLsq, KktOnRankDeficientProblemsWithoutRegularisation) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 8; ++trial) {
    // Rank 20 of 53 columns, and duplicated columns: the minimiser is not unique.
    MatrixXd B = random_matrix(204, 20, rng) * random_matrix(20, 53, rng);
    B.col(5) = B.col(4);
    const VectorXd d = random_vector(204, rng, 5.0);
    const fg::BoundedLsqSolver solver(B);
    const fg::BoundedLsqResult r = solver.solve(d);
    EXPECT_TRUE(r.converged) << "trial " << trial;
    EXPECT_LE(relative_kkt(solver, r.w, d), 1e-9) << "trial " << trial;
  }
}

// With the linear sparsity term a dependent column can have a wrong multiplier at a subproblem
// optimum, which sends the solver along the null direction it opens.
TEST(BoundedLsq, KktWithDependentColumnsAndSparsity) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    MatrixXd B = random_matrix(40, 12, rng);
    B.col(3) = 2.0 * B.col(2);
    B.col(7) = 0.5 * (B.col(0) + B.col(1));
    B.col(9) = -B.col(8);
    const VectorXd d = B * VectorXd::Constant(12, 0.5) + random_vector(40, rng, 0.3);
    fg::BoundedLsqOptions options;
    options.l1 = 0.05 * (B.transpose() * d).lpNorm<Eigen::Infinity>();
    const fg::BoundedLsqSolver solver(B, options);
    const fg::BoundedLsqResult r = solver.solve(d);
    EXPECT_TRUE(r.converged) << "trial " << trial;
    EXPECT_LE(relative_kkt(solver, r.w, d), 1e-9) << "trial " << trial;
    // Started with the "wrong" member of each dependent group free.
    VectorXd warm = VectorXd::Constant(12, 0.5);
    warm[3] = warm[7] = warm[9] = 0.0;
    const fg::BoundedLsqResult from_warm = solver.solve(d, &warm);
    EXPECT_TRUE(from_warm.converged) << "trial " << trial;
    EXPECT_LE(relative_kkt(solver, from_warm.w, d), 1e-9) << "trial " << trial;
    // Convex: every KKT point has the optimal objective.
    EXPECT_NEAR(from_warm.objective, r.objective, 1e-12 * r.objective) << "trial " << trial;
  }
}

TEST(BoundedLsq, KktWithMoreShapesThanRows) {
  std::mt19937 rng(4);
  for (double l2 : {0.0, 1e-6, 1e-2}) {
    for (int trial = 0; trial < 10; ++trial) {
      const MatrixXd B = random_matrix(30, 80, rng);
      const VectorXd d = random_vector(30, rng, 4.0);
      fg::BoundedLsqOptions options;
      options.l2 = l2;
      const fg::BoundedLsqSolver solver(B, options);
      const fg::BoundedLsqResult r = solver.solve(d);
      EXPECT_TRUE(r.converged) << "l2 " << l2 << " trial " << trial;
      EXPECT_LE(relative_kkt(solver, r.w, d), 1e-9) << "l2 " << l2 << " trial " << trial;
    }
  }
}

TEST(BoundedLsq, KktOnIllConditionedProblems) {
  std::mt19937 rng(5);
  for (double l2 : {0.0, 1e-10}) {
    for (int trial = 0; trial < 10; ++trial) {
      // Column pairs that differ by 1e-7: condition number of B about 1e7 (1e14 for BᵀB).
      const MatrixXd base = random_matrix(204, 26, rng);
      MatrixXd B(204, 52);
      B << base, base + 1e-7 * random_matrix(204, 26, rng);
      const VectorXd d = base * VectorXd::Constant(26, 0.5) + random_vector(204, rng, 0.1);
      fg::BoundedLsqOptions options;
      options.l2 = l2;
      const fg::BoundedLsqSolver solver(B, options);
      const fg::BoundedLsqResult r = solver.solve(d);
      EXPECT_TRUE(r.converged) << "l2 " << l2 << " trial " << trial;
      EXPECT_LE(relative_kkt(solver, r.w, d), 1e-9) << "l2 " << l2 << " trial " << trial;
    }
  }
}

TEST(BoundedLsq, PriorTemporalAndSparsityTermsReachKkt) {
  std::mt19937 rng(6);
  const MatrixXd B = random_matrix(60, 20, rng);
  fg::BoundedLsqOptions options;
  options.l2 = 0.3;
  options.temporal = 0.5;
  options.l1 = 0.2;
  const fg::BoundedLsqSolver solver(B, options);
  const VectorXd d = B * VectorXd::Constant(20, 0.4) + random_vector(60, rng);
  const VectorXd prior = (random_vector(20, rng).array().abs() * 0.5).matrix();
  const VectorXd previous = (random_vector(20, rng).array().abs() * 0.5).matrix();
  const fg::BoundedLsqResult r = solver.solve(d, nullptr, &prior, &previous);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(relative_kkt(solver, r.w, d, &prior, &previous), 1e-9);
  EXPECT_NEAR(r.objective, solver.objective(r.w, d, &prior, &previous), 1e-12);
  // The sparsity term zeroes more weights than the plain problem.
  const fg::BoundedLsqResult plain = fg::BoundedLsqSolver(B).solve(d);
  EXPECT_GE((r.w.array() == 0).count(), (plain.w.array() == 0).count());
}

TEST(BoundedLsq, GeneralBoxBounds) {
  std::mt19937 rng(7);
  const MatrixXd B = random_matrix(40, 15, rng);
  const VectorXd d = random_vector(40, rng, 6.0);
  fg::BoundedLsqOptions options;
  options.lower_bounds = VectorXd::Constant(15, -1.0);
  options.upper_bounds = VectorXd::LinSpaced(15, 0.5, 2.0);
  const fg::BoundedLsqSolver solver(B, options);
  const fg::BoundedLsqResult r = solver.solve(d);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(relative_kkt(solver, r.w, d), 1e-9);
}

TEST(BoundedLsq, WarmStartReachesTheSameOptimum) {
  std::mt19937 rng(8);
  const MatrixXd B = random_matrix(204, 53, rng);
  fg::BoundedLsqOptions options;
  options.l2 = 1e-3;
  const fg::BoundedLsqSolver solver(B, options);
  fg::BoundedLsqState state;
  VectorXd w_true = VectorXd::Constant(53, 0.5);
  for (int frame = 0; frame < 30; ++frame) {
    w_true = (w_true + random_vector(53, rng, 0.1)).cwiseMax(-0.2).cwiseMin(1.2);
    const VectorXd d = B * w_true;
    const fg::BoundedLsqResult warm = solver.solve(d, state);
    const fg::BoundedLsqResult cold = solver.solve(d);
    const VectorXd start = VectorXd::Constant(53, 0.5);
    const fg::BoundedLsqResult from_vector = solver.solve(d, &start);
    EXPECT_LT((warm.w - cold.w).lpNorm<Eigen::Infinity>(), 1e-9) << "frame " << frame;
    EXPECT_LT((from_vector.w - cold.w).lpNorm<Eigen::Infinity>(), 1e-9) << "frame " << frame;
    EXPECT_LE(relative_kkt(solver, warm.w, d), 1e-9) << "frame " << frame;
    EXPECT_LE(warm.iterations, cold.iterations) << "frame " << frame;
  }
}

// One state carried over thousands of frames (many factor updates, periodic rebuilds).
TEST(BoundedLsq, LongWarmSequenceStaysAccurate) {
  std::mt19937 rng(12);
  const MatrixXd B = random_matrix(60, 20, rng);
  const fg::BoundedLsqSolver solver(B);
  fg::BoundedLsqState state;
  VectorXd w = VectorXd::Constant(20, 0.5);
  long changes = 0;
  for (int frame = 0; frame < 3000; ++frame) {
    w = (w + random_vector(20, rng, 0.1)).cwiseMax(-0.3).cwiseMin(1.3);
    const VectorXd d = B * w + random_vector(60, rng, 0.01);
    const fg::BoundedLsqResult r = solver.solve(d, state);
    changes += r.iterations;
    if (frame % 250 == 249) {
      EXPECT_LE(relative_kkt(solver, r.w, d), 1e-9) << "frame " << frame;
      EXPECT_LT((r.w - solver.solve(d).w).lpNorm<Eigen::Infinity>(), 1e-9) << "frame " << frame;
    }
  }
  EXPECT_GT(changes, 3000);  // the active set really moved
}

TEST(BoundedLsq, BatchIsIndependentOfThreadCountAndOptimal) {
  std::mt19937 rng(9);
  const MatrixXd B = random_matrix(204, 53, rng);
  const MatrixXd D = B * (random_matrix(53, 400, rng).array() * 0.4 + 0.4).matrix() +
                     0.05 * random_matrix(204, 400, rng);
  fg::BoundedLsqOptions options;
  options.l2 = 1e-4;
  const fg::BoundedLsqSolver solver(B, options);
  fg::BoundedLsqBatchOptions batch;
  batch.chunk_frames = 64;
  fg::BoundedLsqBatchResult one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = fg::solve_bounded_lsq_batch(solver, D, batch);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = fg::solve_bounded_lsq_batch(solver, D, batch);
  }
  EXPECT_EQ(one.unconverged_frames, 0);
  EXPECT_TRUE((one.W.array() == two.W.array()).all()) << "results depend on the thread count";
  for (int f = 0; f < D.cols(); f += 97) {
    const VectorXd d = D.col(f);
    const VectorXd w = one.W.row(f).transpose();
    EXPECT_LE(relative_kkt(solver, w, d), 1e-9) << "frame " << f;
    EXPECT_NEAR(one.objective[f], solver.objective(w, d), 1e-9 * (1 + one.objective[f]));
  }
}

TEST(BoundedLsq, TemporalBatchIsOneCausalSequence) {
  std::mt19937 rng(10);
  const MatrixXd B = random_matrix(50, 12, rng);
  const MatrixXd D = B * (random_matrix(12, 40, rng).array() * 0.5 + 0.5).matrix();
  fg::BoundedLsqOptions options;
  options.temporal = 0.7;
  const fg::BoundedLsqSolver solver(B, options);
  const fg::BoundedLsqBatchResult batch = fg::solve_bounded_lsq_batch(solver, D, {8, nullptr});
  VectorXd previous;
  for (int f = 0; f < D.cols(); ++f) {
    const VectorXd d = D.col(f);
    const fg::BoundedLsqResult r = solver.solve(d, nullptr, nullptr, f ? &previous : nullptr);
    EXPECT_LT((batch.W.row(f).transpose() - r.w).lpNorm<Eigen::Infinity>(), 1e-10) << "frame " << f;
    EXPECT_LE(relative_kkt(solver, r.w, d, nullptr, f ? &previous : nullptr), 1e-9);
    previous = batch.W.row(f).transpose();
  }
}

TEST(BoundedLsq, RejectsBadInput) {
  const MatrixXd B = MatrixXd::Identity(4, 3);
  EXPECT_THROW(fg::BoundedLsqSolver(MatrixXd(0, 3)), fg::InputError);
  fg::BoundedLsqOptions inverted;
  inverted.lower = 1, inverted.upper = 0;
  EXPECT_THROW(fg::BoundedLsqSolver(B, inverted), fg::InputError);
  fg::BoundedLsqOptions negative;
  negative.l2 = -1;
  EXPECT_THROW(fg::BoundedLsqSolver(B, negative), fg::InputError);
  fg::BoundedLsqOptions l1_signed;
  l1_signed.l1 = 1, l1_signed.lower = -1;
  EXPECT_THROW(fg::BoundedLsqSolver(B, l1_signed), fg::InputError);
  MatrixXd zero_column = B;
  zero_column.col(1).setZero();
  EXPECT_THROW(fg::BoundedLsqSolver{zero_column}, fg::InputError);
  fg::BoundedLsqOptions regularised;
  regularised.l2 = 1e-3;
  EXPECT_NO_THROW(fg::BoundedLsqSolver(zero_column, regularised));
  const fg::BoundedLsqSolver solver(B);
  EXPECT_THROW(solver.solve(VectorXd::Zero(5)), fg::InputError);
  VectorXd nan = VectorXd::Zero(4);
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solver.solve(nan), fg::InputError);
  EXPECT_THROW(fg::solve_bounded_lsq_batch(solver, MatrixXd::Zero(3, 2)), fg::InputError);
}

// SciPy lsq_linear(method='bvls') solutions stored by scripts/make_bvls_fixtures.py.
TEST(BoundedLsq, AgreesWithScipyBvlsOnStoredFixtures) {
  const std::filesystem::path folder =
      std::filesystem::path(FACEGRAPH_SOURCE_DIR) / "tests" / "data" / "bvls";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    std::ifstream in(entry.path());
    const nlohmann::json doc = nlohmann::json::parse(in);
    const int rows = doc["rows"], cols = doc["cols"];
    const auto vec = [&](const char* key) {
      const std::vector<double> v = doc[key];
      return VectorXd(Eigen::Map<const VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    };
    const std::vector<double> b = doc["B"];
    ASSERT_EQ(static_cast<int>(b.size()), rows * cols) << entry.path();
    const MatrixXd B =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            b.data(), rows, cols);
    fg::BoundedLsqOptions options;
    options.lower_bounds = vec("lower");
    options.upper_bounds = vec("upper");
    options.l2 = doc["l2"];
    const VectorXd d = vec("d"), prior = vec("prior"), scipy_w = vec("scipy_w");
    const fg::BoundedLsqSolver solver(B, options);
    const fg::BoundedLsqResult r = solver.solve(d, nullptr, &prior);
    const double scipy = solver.objective(scipy_w, d, &prior);
    EXPECT_NEAR(scipy, doc["scipy_objective"].get<double>(), 1e-12 * scipy) << entry.path();
    EXPECT_TRUE(r.converged) << entry.path();
    EXPECT_NEAR(r.objective, scipy, 1e-10 * scipy) << entry.path();
    EXPECT_LE(relative_kkt(solver, r.w, d, &prior), 1e-9) << entry.path();
  }
  EXPECT_GE(count, 5) << "fixtures missing from " << folder;
}

}  // namespace
