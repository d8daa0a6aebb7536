// The spacetime cutoff chosen by held-out frames, on procedural shots with a known answer: smooth
// weights through a random marker basis, with and without marker noise.
#include "core/smoothing_cutoff.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace fg {
namespace {

constexpr int kMarkers = 30, kShapes = 6, kFrames = 240;
constexpr double kFps = 60;

struct Shot {
  Eigen::MatrixXd B;  // #3M×#K
  Eigen::MatrixXd D;  // #3M×#F
  Eigen::MatrixXd observed;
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
  return s;
}

SmoothingCutoffChoice choose(const Shot& s) {
  WeightSolveOptions o;
  o.fps = kFps;
  const std::vector<std::string> names = {"a", "b", "c", "d", "e", "f"};
  return choose_smoothing_cutoff(s.B, s.D, s.observed, o, resolve_shape_relations({}, names));
}

// The half-rate shots' Nyquist frequency bounds the ladder: at 60 fps it starts at 11.3 Hz.
TEST(SmoothingCutoff, TheLadderStartsUnsmoothedAndStaysBelowHalfRateNyquist) {
  const std::vector<double> at60 = smoothing_cutoff_ladder(60);
  ASSERT_EQ(at60.size(), 7u);
  EXPECT_EQ(at60.front(), 0);
  EXPECT_NEAR(at60[1], 16 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(at60.back(), 2, 1e-12);
  EXPECT_EQ(smoothing_cutoff_ladder(130).size(), 8u);  // 16 Hz too
  for (double hz : smoothing_cutoff_ladder(24)) EXPECT_LT(hz, 6);
}

// Without noise every candidate's error is only how far the motion bends between two solved
// frames, and smoothing only flattens the motion more.
TEST(SmoothingCutoff, ANoiseFreeShotIsNotSmoothed) {
  const SmoothingCutoffChoice c = choose(smooth_shot(0));
  EXPECT_EQ(c.hz, 0);
  EXPECT_EQ(c.candidates_hz.size(), 3u);  // it stopped after two worse candidates
  EXPECT_LT(c.held_out_error[0], c.held_out_error[1]);
}

// With noise on slow motion, smoothing removes noise the held-out frames do not share.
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
  s = smooth_shot(0);
  s.D = s.D.leftCols(5).eval();  // too short to hold frames out
  s.observed = s.observed.leftCols(5).eval();
  EXPECT_EQ(choose(s).hz, 0);
  EXPECT_TRUE(choose(s).candidates_hz.empty());
}

}  // namespace
}  // namespace fg
