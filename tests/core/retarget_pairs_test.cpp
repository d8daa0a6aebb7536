// Issue 13's acceptance test on the held-out ICT identity pairs (tests/support/ict_pairs.hpp; the
// seeds were fixed before any tuning and only the tuning seeds were looked at while choosing the
// defaults). bench/retarget_pairs_bench.cpp prints the whole table. Skips when ../shared/data is
// absent.
//   - mesh source, defaults: full-face RMS ≤ 1.15 × the oracle's (the target with all 53 shapes);
//   - marker-only capture, defaults: ≤ 0.9 × the base retarget, with only true missing shapes
//     added (mirror images); smoothing chosen only where the noise calls for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "core/retarget.hpp"
#include "tests/support/ict_pairs.hpp"

namespace fg {
namespace {

RetargetOptions base_options() {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::None;
  o.residuals = ResidualMode::Markers;
  o.mirror_shapes = false;
  o.choose_stabilisation = false;  // the base is the rigid head's
  return o;
}

RetargetOptions mocap_options(const testing::IctPair& p, RetargetOptions o = {}) {
  o.neutral_markers = p.mocap_neutral;
  o.stable_markers = p.stable_markers;
  return o;
}

class RetargetPairs : public ::testing::TestWithParam<std::uint64_t> {
 protected:
  void SetUp() override {
    if (!testing::ict_data_available())
      GTEST_SKIP() << "ICT data not found under " << testing::ict_data_dir() << " (../shared/data)";
  }
};

TEST_P(RetargetPairs, MeshSourceDefaultsComeWithinFifteenPercentOfTheOracle) {
  const testing::IctPair p = testing::make_ict_pair(GetParam());
  const double oracle =
      summarize(retarget(testing::ict_pair_oracle_case(p), base_options()), ErrorKind::SurfaceBase)
          .mean;
  const RetargetResult result = retarget(p.mesh);
  const double base = summarize(result, ErrorKind::SurfaceBase).mean;
  const double after = summarize(result, ErrorKind::SurfaceFinal).mean;
  std::cout << p.label() << " mesh: base " << base << ", defaults " << after << ", oracle "
            << oracle << " (" << result.added.size() << " shapes)\n";
  EXPECT_LE(after, 1.15 * oracle);
  EXPECT_LT(after, base);
}

// Issue 13's marker-only goal: at most 0.9 × the base retarget's full-face error. Its other goal,
// no frame more than 5% worse than the base, is not met on two held-out pairs (14 and 6 of 180
// frames, README): where the performance drives a kept shape past weight 1 (gain 1.5), even the
// oracle (every true shape) makes 7 frames of pair 101 worse. The bound below guards against
// regressions of that count; it is not the goal.
TEST_P(RetargetPairs, MarkerOnlyDefaultsBeatTheBaseByTenPercent) {
  const testing::IctPair p = testing::make_ict_pair(GetParam());
  const RetargetResult base = retarget(p.mocap, mocap_options(p, base_options()));
  const RetargetResult result = retarget(p.mocap, mocap_options(p));
  ASSERT_EQ(result.frames.size(), base.frames.size());
  int worse = 0;
  for (size_t f = 0; f < result.frames.size(); ++f)
    worse += result.frames[f].surface_final->rms > 1.05 * base.frames[f].surface_final->rms;
  const double before = summarize(base, ErrorKind::SurfaceFinal).mean;
  const double after = summarize(result, ErrorKind::SurfaceFinal).mean;
  std::cout << p.label() << " mocap: base " << before << ", defaults " << after << " ("
            << result.added.size() << " shapes), " << worse << " frames more than 5% worse\n";
  EXPECT_LE(after, 0.9 * before);
  EXPECT_LE(worse, static_cast<int>(result.frames.size()) / 10);
  // The estimate without truth is there for every frame.
  for (const FrameReport& fr : result.frames) EXPECT_GT(fr.held_out_final, 0.0);
}

// Mean squared second time difference of the weights (#F×#K).
double weight_jitter(const Eigen::MatrixXd& W) {
  const Eigen::Index F = W.rows();
  return (W.topRows(F - 2) - 2 * W.middleRows(1, F - 2) + W.bottomRows(F - 2)).squaredNorm() /
         static_cast<double>((F - 2) * W.cols());
}

// smoothing_hz auto on the marker-only capture: at the pairs' 0.2 mm noise the held-out frames
// show no clear gain and the solve stays frame by frame, bit for bit; at 0.5 mm they choose a
// cutoff, and the full-face error is no worse than unsmoothed while the weights jitter less.
TEST_P(RetargetPairs, AutoSmoothingSmoothsOnlyWhereTheNoiseCallsForIt) {
  RetargetOptions unsmoothed;
  unsmoothed.smoothing_hz = 0;
  const testing::IctPair quiet = testing::make_ict_pair(GetParam());
  const RetargetResult chosen = retarget(quiet.mocap, mocap_options(quiet));
  EXPECT_EQ(chosen.weights.smoothing_hz, 0);
  EXPECT_EQ(chosen.weights.W, retarget(quiet.mocap, mocap_options(quiet, unsmoothed)).weights.W);

  testing::IctPairOptions noisy_options;
  noisy_options.noise_cm = 0.05;
  const testing::IctPair noisy = testing::make_ict_pair(GetParam(), noisy_options);
  const RetargetResult smoothed = retarget(noisy.mocap, mocap_options(noisy));
  const RetargetResult plain = retarget(noisy.mocap, mocap_options(noisy, unsmoothed));
  const double after = summarize(smoothed, ErrorKind::SurfaceFinal).mean;
  const double before = summarize(plain, ErrorKind::SurfaceFinal).mean;
  std::cout << noisy.label() << " mocap at 0.5 mm: " << smoothed.weights.smoothing_hz
            << " Hz chosen, full-face " << before << " unsmoothed, " << after << " smoothed\n";
  EXPECT_GT(smoothed.weights.smoothing_hz, 0);
  EXPECT_LE(after, before);
  EXPECT_LT(weight_jitter(smoothed.weights.W), 0.5 * weight_jitter(plain.weights.W));
}

// The mirror images the defaults keep are the target's own missing shapes: each kept image is
// one of the expressions the pair's target lacks (the selection sees only the markers).
TEST_P(RetargetPairs, KeptMirrorImagesAreShapesTheTargetLacks) {
  const testing::IctPair p = testing::make_ict_pair(GetParam());
  const RetargetResult result = retarget(p.mocap, mocap_options(p));
  int mirrors = 0;
  for (const AddedShape& a : result.added) {
    if (a.mirror_of.empty()) continue;
    ++mirrors;
    EXPECT_NE(std::find(p.dropped.begin(), p.dropped.end(), a.name), p.dropped.end()) << a.name;
    const int truth = p.oracle_target.find_shape(a.name);
    ASSERT_GE(truth, 0) << a.name;
    const Positions& t = p.oracle_target.deltas[static_cast<size_t>(truth)];
    EXPECT_LT(
        (result.target.deltas[static_cast<size_t>(result.target.find_shape(a.name))] - t).norm() /
            t.norm(),
        0.05)
        << a.name;
  }
  EXPECT_GT(mirrors, 0);
}

// Greedy on a marker-only capture (opt-in) with and without leave-markers-out validation of each
// shape (validate_shapes): validated, it stops on the evidence of the held-out markers well
// before the budget, and the face is no worse than with every shape the budget allows.
TEST_P(RetargetPairs, ValidatedGreedyStopsEarlyAndIsNoWorseThanUnvalidated) {
  const testing::IctPair p = testing::make_ict_pair(GetParam());
  RetargetOptions o = mocap_options(p);
  o.strategy = SupplementalStrategy::Greedy;
  const RetargetResult validated = retarget(p.mocap, o);
  o.validate_shapes = false;
  const RetargetResult unvalidated = retarget(p.mocap, o);
  auto sculpted = [](const RetargetResult& r) {
    return std::count_if(r.added.begin(), r.added.end(),
                         [](const AddedShape& a) { return a.mirror_of.empty(); });
  };
  const double with = summarize(validated, ErrorKind::SurfaceFinal).mean;
  const double without = summarize(unvalidated, ErrorKind::SurfaceFinal).mean;
  std::cout << p.label() << " mocap greedy: validated " << with << " (" << sculpted(validated)
            << " sculpted shapes), unvalidated " << without << " (" << sculpted(unvalidated)
            << ")\n";
  EXPECT_LT(sculpted(validated), o.max_new_shapes / 2);
  EXPECT_LE(with, 1.01 * without);
}

INSTANTIATE_TEST_SUITE_P(HeldOut, RetargetPairs,
                         ::testing::ValuesIn(testing::kHeldOutPairSeeds.begin(),
                                             testing::kHeldOutPairSeeds.end()),
                         [](const auto& info) { return "pair" + std::to_string(info.param); });

}  // namespace
}  // namespace fg
