// The spacetime cutoff chosen by held-out markers, on procedural shots with a known answer: smooth
// weights through a random marker basis, with and without marker noise.
#include "core/smoothing_cutoff.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/marker_validation.hpp"

namespace fg {
namespace {

constexpr int kMarkers = 30, kShapes = 6, kFrames = 240;
constexpr double kFps = 60;

struct Shot {
  Eigen::MatrixXd B;  // #3M×#K
  Eigen::MatrixXd D;  // #3M×#F
  Eigen::MatrixXd observed;
  std::vector<int> fold_of;
};

// Weights that move slowly (below 1 Hz) inside [0, 1], seen through a random basis, plus noise
// of σ `noise` per coordinate (the basis's entries are of order 1).
Shot smooth_shot(double noise) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Shot s;
  s.B = Eigen::MatrixXd::NullaryExpr(3 * kMarkers, kShapes, [&] { return normal(rng); });
  Eigen::MatrixXd W(kFrames, kShapes);
  for (int f = 0; f < kFrames; ++f)
    for (int k = 0; k < kShapes; ++k)
      W(f, k) = 0.5 + 0.4 * std::sin(2 * 3.14159265358979 * (0.3 + 0.1 * k) * f / kFps + k);
  s.D = s.B * W.transpose();
  s.D += Eigen::MatrixXd::NullaryExpr(s.D.rows(), s.D.cols(), [&] { return noise * normal(rng); });
  s.observed = Eigen::MatrixXd::Ones(kMarkers, kFrames);
  std::vector<int> all(kMarkers);
  for (int m = 0; m < kMarkers; ++m) all[static_cast<size_t>(m)] = m;
  s.fold_of = marker_folds(kMarkers, {all}, 5);
  return s;
}

SmoothingCutoffChoice choose(const Shot& s) {
  WeightSolveOptions o;
  o.fps = kFps;
  const std::vector<std::string> names = {"a", "b", "c", "d", "e", "f"};
  return choose_smoothing_cutoff(s.B, s.D, s.observed, s.fold_of, o,
                                 resolve_shape_relations({}, names));
}

TEST(SmoothingCutoff, TheLadderStartsUnsmoothedAndStaysBelowNyquist) {
  const std::vector<double> at60 = smoothing_cutoff_ladder(60);
  ASSERT_EQ(at60.size(), 8u);
  EXPECT_EQ(at60.front(), 0);
  EXPECT_DOUBLE_EQ(at60[1], 16);
  EXPECT_NEAR(at60.back(), 2, 1e-12);
  for (double hz : smoothing_cutoff_ladder(24)) EXPECT_LT(hz, 12);
}

// Without noise the unsmoothed solve predicts the held-out markers exactly, and any smoothing
// only flattens the motion.
TEST(SmoothingCutoff, ANoiseFreeShotIsNotSmoothed) {
  const SmoothingCutoffChoice c = choose(smooth_shot(0));
  EXPECT_EQ(c.hz, 0);
  ASSERT_GE(c.candidates_hz.size(), 3u);  // it stopped after two worse candidates
  EXPECT_EQ(c.candidates_hz.size(), 3u);
  EXPECT_LT(c.held_out_error[0], c.held_out_error[1]);
}

// With noise on slow motion, smoothing removes noise the held-out markers do not share.
TEST(SmoothingCutoff, ANoisySmoothShotIsSmoothed) {
  const SmoothingCutoffChoice c = choose(smooth_shot(0.3));
  EXPECT_GT(c.hz, 0);
  EXPECT_LE(c.hz, 8);
  // The chosen candidate is within one standard error of the best, and beats no smoothing.
  size_t chosen = 0;
  while (c.candidates_hz[chosen] != c.hz) ++chosen;
  EXPECT_LT(c.held_out_error[chosen], c.held_out_error[0]);
}

TEST(SmoothingCutoff, MismatchedSizesAreAnInputError) {
  Shot s = smooth_shot(0);
  s.observed = Eigen::MatrixXd::Ones(kMarkers - 1, kFrames);
  EXPECT_THROW(choose(s), InputError);
}

}  // namespace
}  // namespace fg
