// The pipeline on the real ICT-FaceKit face driven by a real ARKit capture
// (tests/support/ict_case.hpp; issue 3, Accuracy): dense residuals must cut the full-face error of
// the base solve by ≥ 30%. Skips when ../shared/data is absent.
#include <gtest/gtest.h>

#include <iostream>

#include "core/retarget.hpp"
#include "tests/support/ict_case.hpp"

namespace fg {
namespace {

class RetargetIct : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (testing::ict_data_available()) ict_ = new testing::IctCase(testing::make_ict_case());
  }
  static void TearDownTestSuite() { delete ict_; }
  void SetUp() override {
    if (!ict_)
      GTEST_SKIP() << "ICT data not found under " << testing::ict_data_dir() << " (../shared/data)";
  }
  static testing::IctCase* ict_;
};
testing::IctCase* RetargetIct::ict_ = nullptr;

TEST_F(RetargetIct, CaseIsWhatIssue3Describes) {
  EXPECT_EQ(ict_->c.target.num_shapes(), 33);
  EXPECT_EQ(ict_->oracle_target.num_shapes(), 53);
  EXPECT_EQ(ict_->c.source.num_frames(), 180);
  EXPECT_EQ(ict_->c.markers.size(), 68);
  EXPECT_EQ(ict_->c.markers.indices_in_region("upper").size(), 31u);
  // The capture drives the face: some weights are well above zero, all lie in [0, 1].
  EXPECT_GT(ict_->weights.maxCoeff(), 0.5);
  EXPECT_GE(ict_->weights.minCoeff(), 0.0);
}

TEST_F(RetargetIct, DenseResidualsCutFullFaceErrorByAThird) {
  RetargetOptions o;
  o.residuals = ResidualMode::Dense;
  const RetargetResult dense = retarget(ict_->c, o);
  const double base = summarize(dense, ErrorKind::SurfaceBase).mean;
  const double after = summarize(dense, ErrorKind::SurfaceFinal).mean;
  std::cout << "ICT full-face RMS: base " << base << ", dense " << after << " ("
            << dense.added.size() << " shapes)\n";
  EXPECT_FALSE(dense.added.empty());
  EXPECT_LE(after, 0.7 * base);
  EXPECT_LT(summarize(dense, ErrorKind::MarkerFinal).mean,
            summarize(dense, ErrorKind::MarkerBase).mean);
  // Here the source's and the target's expressions agree, so no frame may get worse.
  for (const FrameReport& fr : dense.frames) {
    EXPECT_LE(fr.surface_final->rms, 1.05 * fr.surface_base->rms) << "frame " << fr.frame_number;
    EXPECT_LE(fr.marker_final.rms, 1.05 * fr.marker_base.rms) << "frame " << fr.frame_number;
  }
}

TEST_F(RetargetIct, MarkerModeLowersMarkerErrorAndOracleBoundsTheBase) {
  const RetargetResult markers = retarget(ict_->c, paper_options());
  EXPECT_LT(summarize(markers, ErrorKind::MarkerFinal).mean,
            summarize(markers, ErrorKind::MarkerBase).mean);
  RetargetOptions none;
  none.strategy = SupplementalStrategy::None;
  const RetargetResult oracle = retarget(testing::ict_oracle_case(*ict_), none);
  // With every expression the target can follow the source: far below the 33-shape base.
  EXPECT_LT(summarize(oracle, ErrorKind::SurfaceBase).mean,
            summarize(markers, ErrorKind::SurfaceBase).mean);
  EXPECT_LT(summarize(oracle, ErrorKind::MarkerBase).mean,
            summarize(markers, ErrorKind::MarkerBase).mean);
}

}  // namespace
}  // namespace fg
