// The retarget pipeline on the procedural sample (issue 3, Accuracy): the frames where the
// generator's missing shapes peak are flagged; on the flagged frames marker RMS drops ≥ 50% and,
// with dense residuals, full-surface RMS against the ground truth drops ≥ 30% versus base NNLS;
// no frame gets more than 5% worse: marker RMS in the paper's mode, marker and surface RMS with
// dense residuals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "core/retarget.hpp"
#include "samples/face_animation.hpp"
#include "samples/sample_case.hpp"
#include "samples/sample_manifest.hpp"
#include "tests/support/retarget_expectations.hpp"

namespace fg {
namespace {

using testing::expect_no_frame_worse;
using testing::flagged_frames;

class RetargetSample : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sample_ = new samples::SampleCase(samples::make_sample_case({}));
    c_ = new RetargetCase(sample_->to_retarget_case());
  }
  static void TearDownTestSuite() {
    delete c_;
    delete sample_;
  }
  static samples::SampleCase* sample_;
  static RetargetCase* c_;
};
samples::SampleCase* RetargetSample::sample_ = nullptr;
RetargetCase* RetargetSample::c_ = nullptr;

// For each missing shape: is one of its peaks (weight ≥ 0.8) within 2 frames of a flagged frame?
std::vector<std::string> missing_shapes_flagged(const samples::SampleCase& sample,
                                                const RetargetResult& r) {
  std::vector<std::string> out;
  const std::vector<int> flagged = flagged_frames(r);
  for (const std::string& name : sample.missing_shapes) {
    const int k = sample.source_weights.find_shape(name);
    bool hit = false;
    for (const samples::WeightPeak& p : samples::weight_peaks(sample.source_weights, k, 0.8))
      for (int f : flagged)
        hit = hit || std::abs(r.frames[static_cast<size_t>(f)].frame_number - p.frame) <= 2;
    if (hit) out.push_back(name);
  }
  return out;
}

TEST_F(RetargetSample, FlagsTheFramesWhereMissingShapesPeak) {
  // The paper's 95% of the variance: per-axis extremes only, so a missing shape whose peak is
  // inside the target's range on every kept axis is not seen (two of the five, here).
  const RetargetResult r = retarget(*c_);
  EXPECT_GE(missing_shapes_flagged(*sample_, r).size(), 3u);
  // Keeping more axes sees all five.
  RetargetOptions o;
  o.variance_kept = 0.99;
  const RetargetResult wide = retarget(*c_, o);
  EXPECT_EQ(missing_shapes_flagged(*sample_, wide), sample_->missing_shapes);
}

TEST_F(RetargetSample, SupplementalShapesHalveMarkerErrorOnFlaggedFrames) {
  const RetargetResult r = retarget(*c_);
  const std::vector<int> flagged = flagged_frames(r);
  ASSERT_FALSE(flagged.empty());
  ASSERT_FALSE(r.added.empty());
  EXPECT_LE(summarize(r, ErrorKind::MarkerFinal, flagged).mean,
            0.5 * summarize(r, ErrorKind::MarkerBase, flagged).mean);
  expect_no_frame_worse(r, false);
}

TEST_F(RetargetSample, DenseResidualsCutSurfaceErrorOnFlaggedFrames) {
  RetargetOptions o;
  o.residuals = ResidualMode::Dense;
  const RetargetResult r = retarget(*c_, o);
  const std::vector<int> flagged = flagged_frames(r);
  ASSERT_FALSE(flagged.empty());
  EXPECT_LE(summarize(r, ErrorKind::MarkerFinal, flagged).mean,
            0.5 * summarize(r, ErrorKind::MarkerBase, flagged).mean);
  EXPECT_LE(summarize(r, ErrorKind::SurfaceFinal, flagged).mean,
            0.7 * summarize(r, ErrorKind::SurfaceBase, flagged).mean);
  EXPECT_LT(summarize(r, ErrorKind::SurfaceFinal).mean, summarize(r, ErrorKind::SurfaceBase).mean);
  // Every frame within 5% of the base, at the markers and on the surface against the truth. The
  // sample's truth is the target's own version of each expression; frame 97 is flagged for
  // jawOpen, which the target has, a little further open (2.8% beyond the target's range,
  // min_excursion_fraction), and a shape made from it would replace the target's jaw by the
  // source's on every jaw frame; and the dense fit keeps each frame's marker error within that of
  // the marker fit (dense_marker_slack).
  expect_no_frame_worse(r, true);
  EXPECT_TRUE(std::none_of(r.added.begin(), r.added.end(),
                           [](const AddedShape& a) { return a.frame_number == 97; }));
}

}  // namespace
}  // namespace fg
