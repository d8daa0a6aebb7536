// The end-to-end pipeline on a synthetic case with a known answer (synthetic_retarget_case.hpp):
// the source has two expressions the target lacks, each peaking at one known frame.
#include "core/retarget.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "core/io/mocap.hpp"
#include "core/io/retarget_report.hpp"
#include "core/retarget_stages.hpp"
#include "core/rigid_fit.hpp"
#include "tests/support/marker_capture.hpp"
#include "tests/support/retarget_expectations.hpp"
#include "tests/support/synthetic_retarget_case.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::expect_no_frame_worse;
using testing::flagged_frames;

class RetargetSynthetic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sample_ = new testing::SyntheticRetargetCase(testing::synthetic_retarget_case());
  }
  static void TearDownTestSuite() { delete sample_; }
  static testing::SyntheticRetargetCase* sample_;
};
testing::SyntheticRetargetCase* RetargetSynthetic::sample_ = nullptr;

// A target lacking smile_R but having smile_L (the synthetic face is symmetric): the mirror image
// of smile_L is kept under smile_R's name, is smile_R, and lowers the face's error; report.json
// says what it mirrors. Without mirror_shapes nothing is added (strategy none).
TEST_F(RetargetSynthetic, AMissingCounterpartComesBackAsTheMirrorImage) {
  RetargetCase c = sample_->c;
  Rig lacking;
  lacking.neutral = c.target.neutral;
  lacking.regions = c.target.regions;
  for (int k = 0; k < c.target.num_shapes(); ++k)
    if (c.target.shape_names[static_cast<size_t>(k)] != "smile_R")
      lacking.add_shape_delta(c.target.shape_names[static_cast<size_t>(k)],
                              c.target.deltas[static_cast<size_t>(k)], "test");
  const Positions smile_r = c.target.deltas[static_cast<size_t>(c.target.find_shape("smile_R"))];
  c.target = lacking;
  RetargetOptions o;
  o.strategy = SupplementalStrategy::None;
  const RetargetResult r = retarget(c, o);
  ASSERT_EQ(r.added.size(), 1u);
  EXPECT_EQ(r.added[0].name, "smile_R");
  EXPECT_EQ(r.added[0].mirror_of, "smile_L");
  EXPECT_EQ(r.added[0].region, "lower");
  const Positions& kept = r.target.deltas[static_cast<size_t>(r.target.find_shape("smile_R"))];
  EXPECT_LT((kept - smile_r).norm(), 1e-3 * smile_r.norm());
  EXPECT_LT(summarize(r, ErrorKind::SurfaceFinal).mean,
            0.9 * summarize(r, ErrorKind::SurfaceBase).mean);
  const auto report = nlohmann::json::parse(retarget_report_json(r, o));
  EXPECT_EQ(report["added_shapes"][0]["mirror_of"], "smile_L");
  EXPECT_FALSE(report["added_shapes"][0].contains("frame"));
  EXPECT_NE(retarget_summary_table(r).find("smile_R (mirror of smile_L)"), std::string::npos);

  o.mirror_shapes = false;
  EXPECT_TRUE(retarget(c, o).added.empty());
}

TEST_F(RetargetSynthetic, PerFrameFlagsTheMissingPeaksAndHalvesTheirMarkerError) {
  const RetargetResult r = retarget(sample_->c, paper_options());
  const std::vector<int> flagged = flagged_frames(r);
  for (size_t j = 0; j < sample_->missing_peak_frames.size(); ++j) {
    const int f = sample_->missing_peak_frames[j];
    // The peak itself or a direct neighbour (the peak is 2 frames wide) holds the extreme.
    const bool hit =
        std::any_of(flagged.begin(), flagged.end(), [&](int g) { return std::abs(g - f) <= 1; });
    EXPECT_TRUE(hit) << "missing expression peaking at frame " << f << " was not flagged";
  }
  ASSERT_FALSE(r.added.empty());
  EXPECT_EQ(r.target.num_shapes(),
            sample_->c.target.num_shapes() + static_cast<int>(r.added.size()));
  EXPECT_EQ(r.deformed.num_shapes(), r.target.num_shapes());
  EXPECT_EQ(r.weights.num_shapes(), r.target.num_shapes());
  EXPECT_EQ(r.added[0].name.rfind("supp_", 0), 0u);
  const ErrorSummary before = summarize(r, ErrorKind::MarkerBase, flagged);
  const ErrorSummary after = summarize(r, ErrorKind::MarkerFinal, flagged);
  EXPECT_LE(after.mean, 0.5 * before.mean)
      << "flagged frames: base " << before.mean << " → " << after.mean;
  expect_no_frame_worse(r, false);
}

TEST_F(RetargetSynthetic, DenseResidualsCutSurfaceErrorAgainstTruth) {
  RetargetOptions o;
  o.residuals = ResidualMode::Dense;
  const RetargetResult r = retarget(sample_->c, o);
  ASSERT_TRUE(r.has_truth);
  const std::vector<int> flagged = flagged_frames(r);
  ASSERT_FALSE(flagged.empty());
  const ErrorSummary before = summarize(r, ErrorKind::SurfaceBase, flagged);
  const ErrorSummary after = summarize(r, ErrorKind::SurfaceFinal, flagged);
  EXPECT_LE(after.mean, 0.7 * before.mean)
      << "surface RMS on flagged frames " << before.mean << " → " << after.mean;
  EXPECT_LE(summarize(r, ErrorKind::MarkerFinal, flagged).mean,
            0.5 * summarize(r, ErrorKind::MarkerBase, flagged).mean);
  expect_no_frame_worse(r, true);
}

TEST_F(RetargetSynthetic, RunsAreRepeatable) {
  RetargetOptions o;
  o.residuals = ResidualMode::Dense;
  const RetargetResult a = retarget(sample_->c, o), b = retarget(sample_->c, o);
  ASSERT_EQ(a.target.num_shapes(), b.target.num_shapes());
  for (int k = 0; k < a.target.num_shapes(); ++k)
    EXPECT_EQ(a.target.deltas[static_cast<size_t>(k)], b.target.deltas[static_cast<size_t>(k)]);
  EXPECT_EQ(a.weights.W, b.weights.W);
}

TEST_F(RetargetSynthetic, NewShapesStayInTheirRegion) {
  // The shell's shapes (the paper's); a target-delta field mixes whole shapes of the rig.
  const RetargetResult r = retarget(sample_->c, paper_options());
  for (size_t i = 0; i < r.added.size(); ++i) {
    const int k = sample_->c.target.num_shapes() + static_cast<int>(i);
    const int region = r.regions.find(r.added[i].region);
    ASSERT_GE(region, 0);
    // Vertices of the other region far from the border (|y| > 0.3) do not move.
    const Positions& d = r.target.deltas[static_cast<size_t>(k)];
    for (int v = 0; v < r.target.num_vertices(); ++v) {
      if (r.regions.vertex_region[static_cast<size_t>(v)] != region &&
          std::abs(r.target.neutral.V(v, 1)) > 0.3) {
        EXPECT_EQ(d.row(v).squaredNorm(), 0.0) << r.added[i].name << " moves vertex " << v;
      }
    }
    EXPECT_GT(d.rowwise().norm().maxCoeff(), 0.0);
  }
}

TEST_F(RetargetSynthetic, StrategyNoneKeepsTheBaseSolve) {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::None;
  o.residuals = ResidualMode::Markers;  // dense residuals fit the final weights on the surface
  const RetargetResult r = retarget(sample_->c, o);
  EXPECT_TRUE(r.added.empty());
  EXPECT_EQ(r.weights.W, r.base_weights.W);
  for (const FrameReport& fr : r.frames) EXPECT_EQ(fr.marker_final.rms, fr.marker_base.rms);
  for (int k = 0; k < r.weights.num_shapes(); ++k) {
    EXPECT_GE(r.weights.W.col(k).minCoeff(), 0.0);
    EXPECT_LE(r.weights.W.col(k).maxCoeff(), 1.0);
  }
}

// Mean squared second time difference of the weights (#F×#K), the jitter smoothing removes.
double weight_jitter(const Eigen::MatrixXd& W) {
  const Eigen::Index F = W.rows();
  const Eigen::MatrixXd second =
      W.topRows(F - 2) - 2 * W.middleRows(1, F - 2) + W.bottomRows(F - 2);
  return second.squaredNorm() / static_cast<double>(second.size());
}

TEST_F(RetargetSynthetic, SpacetimeSmoothingCutsJitterAndKeepsTheLimits) {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::None;
  o.residuals = ResidualMode::Markers;
  const RetargetResult plain = retarget(sample_->c, o);
  o.smoothing_hz = 3;
  const RetargetResult smooth = retarget(sample_->c, o);
  EXPECT_LT(weight_jitter(smooth.weights.W), 0.5 * weight_jitter(plain.weights.W));
  EXPECT_GE(smooth.weights.W.minCoeff(), 0.0);
  EXPECT_LE(smooth.weights.W.maxCoeff(), 1.0);
  // Smoothing changes the fit, not the scale of the error.
  const double plain_rms = summarize(plain, ErrorKind::MarkerFinal, {}).mean;
  const double smooth_rms = summarize(smooth, ErrorKind::MarkerFinal, {}).mean;
  EXPECT_LT(smooth_rms, 2 * plain_rms + 1e-9);

  o.smoothing_hz = 0.6 * sample_->c.source.fps;  // beyond the Nyquist frequency
  EXPECT_THROW(retarget(sample_->c, o), InputError);
}

TEST_F(RetargetSynthetic, ExclusiveGroupsAreNeverBothActive) {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::None;
  o.residuals = ResidualMode::Markers;
  const Eigen::MatrixXd plain = retarget(sample_->c, o).weights.W;
  // The pair of shapes the plain solve has active together in the most frames.
  const auto both_active = [](const Eigen::MatrixXd& W, int a, int b) {
    return ((W.col(a).array() > 0) && (W.col(b).array() > 0)).count();
  };
  int a = 0, b = 1;
  for (int i = 0; i < plain.cols(); ++i)
    for (int j = i + 1; j < plain.cols(); ++j)
      if (both_active(plain, i, j) > both_active(plain, a, b)) a = i, b = j;
  ASSERT_GT(both_active(plain, a, b), 0);

  RetargetCase c = sample_->c;
  c.target.description.exclusive = {
      {c.target.shape_names[static_cast<size_t>(a)], c.target.shape_names[static_cast<size_t>(b)]}};
  o.exclusive = true;
  EXPECT_EQ(both_active(retarget(c, o).weights.W, a, b), 0);
}

TEST_F(RetargetSynthetic, GreedyStaysWithinBudgetAndLowersTheWorstFrame) {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::Greedy;
  o.max_new_shapes = 3;
  const RetargetResult r = retarget(sample_->c, o);
  EXPECT_EQ(r.added.size(), 3u);
  EXPECT_LT(summarize(r, ErrorKind::MarkerFinal).worst,
            0.5 * summarize(r, ErrorKind::MarkerBase).worst);
  // Each pick was the worst (frame, region) at its time: residuals of later picks do not grow.
  for (size_t i = 1; i < r.added.size(); ++i)
    EXPECT_LE(r.added[i].residual_rms, r.added[i - 1].residual_rms + 1e-12);
  expect_no_frame_worse(r, false);
}

TEST_F(RetargetSynthetic, ClusteredRespectsTheBudgetPerRegion) {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::Clustered;
  o.max_new_shapes = 1;
  const RetargetResult r = retarget(sample_->c, o);
  ASSERT_EQ(r.added.size(), 2u);
  EXPECT_NE(r.added[0].region, r.added[1].region);
  EXPECT_LT(summarize(r, ErrorKind::MarkerFinal).mean, summarize(r, ErrorKind::MarkerBase).mean);
  expect_no_frame_worse(r, false);
}

TEST_F(RetargetSynthetic, DifferentSourceTopologyUsesClosestPoints) {
  testing::SyntheticRetargetOptions so;
  so.triangulated_source = true;
  const testing::SyntheticRetargetCase tri = testing::synthetic_retarget_case(so);
  RetargetOptions o;
  o.residuals = ResidualMode::Dense;
  const RetargetResult a = retarget(sample_->c, o);
  const RetargetResult b = retarget(tri.c, o);
  ASSERT_EQ(a.added.size(), b.added.size());
  // Same surface, other faces: the closest points differ from the identity only by the TPS's
  // error between markers, so the corrections nearly agree.
  const double sa = summarize(a, ErrorKind::SurfaceFinal).mean,
               sb = summarize(b, ErrorKind::SurfaceFinal).mean;
  EXPECT_LT(sb, summarize(b, ErrorKind::SurfaceBase).mean);
  EXPECT_NEAR(sb, sa, 0.25 * sa);
}

// The sample's performance seen by a mocap system: markers only, with rigid head motion; the
// options give its neutral (the source neutral at the markers) and stable markers.
RetargetCase marker_capture(const testing::SyntheticRetargetCase& sample, RetargetOptions& o) {
  Positions neutral;
  RetargetCase mocap = testing::marker_capture(sample.c, &neutral);
  o.neutral_markers = neutral;
  // The grid's corners barely move in any expression.
  o.stable_markers = {"m0_0", "m24_0", "m0_24", "m24_24", "m12_0", "m0_12", "m24_12"};
  return mocap;
}

// The same performance seen by a mocap system: markers only, with rigid head motion.
TEST_F(RetargetSynthetic, MarkerOnlySourceRemovesHeadMotion) {
  RetargetOptions o = paper_options();
  const RetargetCase mocap = marker_capture(*sample_, o);
  const RetargetResult with_mesh = retarget(sample_->c, paper_options());
  const RetargetResult r = retarget(mocap, o);
  EXPECT_NEAR(summarize(r, ErrorKind::MarkerBase).mean,
              summarize(with_mesh, ErrorKind::MarkerBase).mean,
              0.1 * summarize(with_mesh, ErrorKind::MarkerBase).mean);
  EXPECT_LE(summarize(r, ErrorKind::MarkerFinal, flagged_frames(r)).mean,
            0.5 * summarize(r, ErrorKind::MarkerBase, flagged_frames(r)).mean);

  o.stable_markers.clear();  // without head motion removal the head motion pollutes everything
  const RetargetResult moving = retarget(mocap, o);
  EXPECT_GT(summarize(moving, ErrorKind::MarkerBase).mean,
            2 * summarize(r, ErrorKind::MarkerBase).mean);

  o.residuals = ResidualMode::Dense;
  EXPECT_INPUT_ERROR(retarget(mocap, o), "dense", "full-mesh");
  o.residuals = ResidualMode::Markers;
  o.stable_markers = {"nose_tip"};
  EXPECT_INPUT_ERROR(retarget(mocap, o), "stable_markers", "nose_tip");
}

// smoothing_hz auto: a full-mesh source is solved frame by frame; a noise-free marker capture,
// where smoothing could only flatten the sharp peaks of the performance, is too (the held-out
// markers choose 0), bit for bit as with smoothing_hz 0.
TEST_F(RetargetSynthetic, AutoSmoothingLeavesNoiseFreeShotsUnsmoothed) {
  RetargetOptions o;
  ASSERT_EQ(o.smoothing_hz, kAutoSmoothing);
  EXPECT_EQ(retarget(sample_->c, o).weights.smoothing_hz, 0);
  const RetargetCase mocap = marker_capture(*sample_, o);
  const RetargetResult chosen = retarget(mocap, o);
  EXPECT_EQ(chosen.weights.smoothing_hz, 0);
  EXPECT_EQ(chosen.base_weights.smoothing_hz, 0);
  o.smoothing_hz = 0;
  EXPECT_EQ(chosen.weights.W, retarget(mocap, o).weights.W);
  o.smoothing_hz = -0.5;
  EXPECT_INPUT_ERROR(retarget(mocap, o), "smoothing_hz", "-1 (auto)");
}

// ... and a noisy capture of the same performance is smoothed: the held-out markers do not share
// the noise the smoothing removes.
TEST_F(RetargetSynthetic, AutoSmoothingSmoothsANoisyCapture) {
  RetargetOptions o;
  RetargetCase mocap = marker_capture(*sample_, o);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.02);  // the expressions move markers by ~0.1
  for (Positions& P : mocap.source.frames)
    P += Positions::NullaryExpr(P.rows(), 3, [&] { return noise(rng); });
  const RetargetResult r = retarget(mocap, o);
  EXPECT_GT(r.weights.smoothing_hz, 0);
  EXPECT_EQ(r.base_weights.smoothing_hz, r.weights.smoothing_hz);
}

// A marker capture with stable markers is retargeted with rigid and with expression-aware head
// stabilisation, and the one whose held-out markers are fitted better is kept: the very result of
// asking for it outright, named in the report. A mesh source, or no stable markers: one retarget.
TEST_F(RetargetSynthetic, MarkerCaptureKeepsTheStabilisationWithTheLowerHeldOutError) {
  RetargetOptions o;
  const RetargetCase mocap = marker_capture(*sample_, o);
  const RetargetResult chosen = retarget(mocap, o);
  ASSERT_TRUE(chosen.choice.has_value());
  ASSERT_EQ(chosen.choice->held_out.size(), 2u);
  EXPECT_EQ(chosen.choice->held_out[0].first, "rigid");
  EXPECT_EQ(chosen.choice->held_out[1].first, "expression");

  RetargetOptions rigid = o;
  rigid.choose_stabilisation = false;
  RetargetOptions aware = rigid;
  aware.expression_stabilisation = true;
  const RetargetResult r = retarget(mocap, rigid);
  const RetargetResult e = retarget(mocap, aware);
  EXPECT_FALSE(r.choice.has_value());
  EXPECT_FALSE(e.choice.has_value());
  const double held_out_rigid = summarize(r, ErrorKind::HeldOutFinal).mean;
  const double held_out_aware = summarize(e, ErrorKind::HeldOutFinal).mean;
  EXPECT_EQ(chosen.choice->held_out[0].second, held_out_rigid);
  EXPECT_EQ(chosen.choice->held_out[1].second, held_out_aware);
  EXPECT_NE(r.weights.W, e.weights.W);  // there is a choice to make
  const bool aware_kept = held_out_aware < held_out_rigid;
  EXPECT_EQ(chosen.choice->chosen_name(), aware_kept ? "expression" : "rigid");
  EXPECT_EQ(chosen.weights.W, (aware_kept ? e : r).weights.W);
  EXPECT_EQ(chosen.target.shape_names, (aware_kept ? e : r).target.shape_names);

  const auto report = nlohmann::json::parse(retarget_report_json(chosen, o));
  EXPECT_EQ(report["choice"]["chosen"], chosen.choice->chosen_name());
  ASSERT_EQ(report["choice"]["candidates"].size(), 2u);
  EXPECT_EQ(report["choice"]["candidates"][1]["held_out_marker_rms_final"], held_out_aware);
  EXPECT_NE(retarget_summary_table(chosen).find("kept " + chosen.choice->chosen_name()),
            std::string::npos);
  EXPECT_FALSE(retarget(sample_->c).choice.has_value());

  o.stable_markers.clear();
  EXPECT_FALSE(retarget(mocap, o).choice.has_value());
}

// Stabilise Head's stage: the rigid match stabilised again with the target's expression is the
// match made with expression stabilisation, bit for bit; a match already stabilised so, or one
// without stable markers, is left as it is.
TEST_F(RetargetSynthetic, ExpressionStabilisationAfterTheMatchIsTheMatchMadeWithIt) {
  RetargetOptions o;
  const RetargetCase mocap = marker_capture(*sample_, o);
  const std::shared_ptr<const Animation> source(std::shared_ptr<const void>(), &mocap.source);
  auto match = [&](const RetargetOptions& with) {
    return match_proportions(mocap.target, mocap.markers, source, std::nullopt,
                             source_marker_options(with), with.tps);
  };
  const ProportionMatch rigid = match(o);
  ASSERT_TRUE(can_stabilise_with_expression(rigid));
  RetargetOptions aware = o;
  aware.expression_stabilisation = true;
  const ProportionMatch expected = match(aware);
  EXPECT_FALSE(can_stabilise_with_expression(expected));
  const ProportionMatch after = stabilise_match_with_expression(rigid, mocap.target);
  EXPECT_EQ(after.D, expected.D);
  EXPECT_NE(after.D, rigid.D);
  EXPECT_EQ(stabilise_match_with_expression(expected, mocap.target).D, expected.D);
  RetargetOptions still = o;
  still.stable_markers.clear();
  EXPECT_FALSE(can_stabilise_with_expression(match(still)));
}

// Two markers (one of them stable) occluded for 20 frames, longer than the reader's max_gap:
// read back from a CSV with empty fields, they drop out of those frames' solves, and the other
// frames are solved exactly as with every marker.
TEST_F(RetargetSynthetic, MarkersOccludedLongerThanMaxGapDropOutOfThoseFrames) {
  RetargetOptions o;
  o.strategy = SupplementalStrategy::None;
  RetargetCase full = marker_capture(*sample_, o);
  const int first = 10, last = 29;
  const std::vector<std::string> hidden = {"m12_12", "m0_0"};
  testing::TempFolder dir;
  write_marker_csv(dir / "full.csv", full.source);
  std::ifstream in(dir / "full.csv");
  std::string header, line;
  std::getline(in, header);
  const auto split = [](const std::string& row) {
    std::vector<std::string> fields;
    std::stringstream stream(row);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    return fields;
  };
  const std::vector<std::string> columns = split(header);
  std::string text = header + "\n";
  for (int f = 0; std::getline(in, line); ++f) {
    std::vector<std::string> fields = split(line);
    for (const std::string& name : hidden) {
      const auto x = std::find(columns.begin(), columns.end(), name + "_x") - columns.begin();
      ASSERT_LT(static_cast<size_t>(x) + 2, fields.size()) << name;
      if (f >= first && f <= last)
        for (int k = 0; k < 3; ++k) fields[static_cast<size_t>(x + k)].clear();
    }
    for (size_t i = 0; i < fields.size(); ++i) text += (i ? "," : "") + fields[i];
    text += "\n";
  }
  testing::write_text(dir / "gap.csv", text);
  RetargetCase gapped = full;
  gapped.source = read_marker_csv(dir / "gap.csv", full.source.fps);
  ASSERT_EQ(gapped.source.gap_fills.size(), 2u);
  EXPECT_EQ(gapped.source.gap_fills[0].method, "dropped");
  full.source = read_marker_csv(dir / "full.csv", full.source.fps);

  const RetargetResult a = retarget(full, o), b = retarget(gapped, o);
  const Eigen::MatrixXd &Wa = a.weights.W, &Wb = b.weights.W;
  for (int f = 0; f < Wa.rows(); ++f) {
    if (f >= first && f <= last) continue;
    EXPECT_LT((Wa.row(f) - Wb.row(f)).cwiseAbs().maxCoeff(), 1e-9) << "frame " << f;
  }
  // In the gap the face follows the other markers: it stays nearer the full capture's than when
  // the reader's placeholder positions are taken as data.
  RetargetCase placeholders = gapped;
  for (MarkerGapFill& fill : placeholders.source.gap_fills) fill.method = "linear";
  const RetargetResult c = retarget(placeholders, o);
  const auto gap_difference = [&](const RetargetResult& r) {
    double sum = 0;
    for (int f = first; f <= last; ++f)
      sum += (r.target.evaluate(r.weights.W.row(f).transpose()) -
              a.target.evaluate(Wa.row(f).transpose()))
                 .squaredNorm();
    return std::sqrt(sum);
  };
  EXPECT_GT(gap_difference(b), 0.0) << "the dropped markers changed nothing";
  EXPECT_LT(gap_difference(b), 0.5 * gap_difference(c));
  // The marker RMS of a gap frame is over the markers with data.
  const std::vector<int> frames_in_gap = {first};
  EXPECT_NE(summarize(b, ErrorKind::MarkerBase, frames_in_gap).mean,
            summarize(c, ErrorKind::MarkerBase, frames_in_gap).mean);

  o.neutral_markers.reset();
  o.neutral_frame = 20;
  EXPECT_INPUT_ERROR(retarget(gapped, o), "neutral_frame 20", "m0_0", "no data");
}

TEST(RetargetOptionsParsing, NamesRoundTripAndBadNamesAreRejected) {
  for (auto s : {SupplementalStrategy::None, SupplementalStrategy::PerFrame,
                 SupplementalStrategy::Greedy, SupplementalStrategy::Clustered})
    EXPECT_EQ(parse_strategy(to_string(s), "--strategy"), s);
  for (auto m : {ResidualMode::Markers, ResidualMode::Dense})
    EXPECT_EQ(parse_residual_mode(to_string(m), "--residuals"), m);
  EXPECT_INPUT_ERROR(parse_strategy("random", "--strategy"), "--strategy", "random");
  EXPECT_INPUT_ERROR(parse_residual_mode("sparse", "--residuals"), "--residuals", "sparse");
}

TEST(RetargetInput, BadOptionsNameTheOption) {
  const testing::SyntheticRetargetCase s = testing::synthetic_retarget_case({8, 6, 2, false});
  RetargetOptions o;
  o.max_new_shapes = -1;
  EXPECT_INPUT_ERROR(retarget(s.c, o), "max_new_shapes");
  o = {};
  o.variance_kept = 1.5;
  EXPECT_INPUT_ERROR(retarget(s.c, o), "variance_kept");
  RetargetCase wrong_truth = s.c;
  wrong_truth.truth->frames.pop_back();
  wrong_truth.truth->frame_numbers.pop_back();
  EXPECT_INPUT_ERROR(retarget(wrong_truth, {}), "truth");
}

}  // namespace
}  // namespace fg
