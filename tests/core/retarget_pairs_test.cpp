// Issue 13's acceptance test on the held-out ICT identity pairs (tests/core/ict_pairs.hpp; the
// seeds were fixed before any tuning and only the tuning seeds were looked at while choosing the
// defaults). bench/retarget_pairs_bench.cpp prints the whole table. Skips when ../shared/data is
// absent.
//   - mesh source, defaults: full-face RMS ≤ 1.15 × the oracle's (the target with all 53 shapes);
//   - marker-only capture, defaults: no frame more than 5% worse than the base retarget.
#include <gtest/gtest.h>

#include <iostream>

#include "core/retarget.hpp"
#include "ict_pairs.hpp"

namespace fg {
namespace {

RetargetOptions base_options() {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::None;
  o.residuals = ResidualMode::Markers;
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

TEST_P(RetargetPairs, MarkerOnlyDefaultsMakeNoFrameWorse) {
  const testing::IctPair p = testing::make_ict_pair(GetParam());
  const RetargetResult base = retarget(p.mocap, mocap_options(p, base_options()));
  const RetargetResult result = retarget(p.mocap, mocap_options(p));
  ASSERT_EQ(result.frames.size(), base.frames.size());
  int worse = 0;
  for (size_t f = 0; f < result.frames.size(); ++f)
    worse += result.frames[f].surface_final->rms > 1.05 * base.frames[f].surface_final->rms;
  std::cout << p.label() << " mocap: base " << summarize(base, ErrorKind::SurfaceFinal).mean
            << ", defaults " << summarize(result, ErrorKind::SurfaceFinal).mean << ", " << worse
            << " frames more than 5% worse\n";
  EXPECT_EQ(worse, 0);
  // The estimate without truth is there for every frame.
  for (const FrameReport& fr : result.frames) EXPECT_GT(fr.held_out_final, 0.0);
}

INSTANTIATE_TEST_SUITE_P(HeldOut, RetargetPairs,
                         ::testing::ValuesIn(testing::kHeldOutPairSeeds.begin(),
                                             testing::kHeldOutPairSeeds.end()),
                         [](const auto& info) { return "pair" + std::to_string(info.param); });

}  // namespace
}  // namespace fg
