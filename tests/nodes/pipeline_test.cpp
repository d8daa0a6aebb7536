// Every face node on the procedural sample, through the sample presets: the graph gives what
// core's retarget() gives, each node does its job, and an edit recomputes only what it must.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "core/io/animation.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/gltf.hpp"
#include "core/io/retarget_case.hpp"
#include "core/io/retarget_report.hpp"
#include "core/io/rig.hpp"
#include "core/io/rig_description.hpp"
#include "core/io/vertex_mask.hpp"
#include "core/io/weights.hpp"
#include "core/region_assignment.hpp"
#include "core/retarget.hpp"
#include "core/retarget_stages.hpp"
#include "core/rig_description.hpp"
#include "nodes/face_values.hpp"
#include "nodes/option_params.hpp"
#include "tests/support/gltf_validator.hpp"
#include "tests/support/marker_capture.hpp"
#include "tests/support/sample_graph.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using graph::Plug;
using testing::load_sample_preset;
using testing::sample_root;

const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new testing::SampleCaseCleanup);

struct SampleRun {
  std::unique_ptr<graph::Graph> graph = load_sample_preset("supplemental_retarget.json");
  graph::Cache cache;
  graph::Evaluator evaluator{*graph, cache};

  template <class T>
  const T& get(const std::string& dotted) {
    last = evaluator.evaluate(graph->plug(dotted));
    EXPECT_TRUE(last.ok()) << last.error;
    if (!last.ok()) throw std::runtime_error(last.error);
    const T* value = graph::value_if<T>(*last.value);
    if (!value) throw std::runtime_error(dotted + " has type " + std::string(last.value->type()));
    return *value;
  }
  graph::EvalResult last;
};

TEST(NodesPipeline, GraphReproducesCoreRetarget) {
  SampleRun run;
  const auto& report = run.get<nodes::RetargetReport>("Report.report");
  const Weights& weights = run.get<Weights>("FinalSolve.weights");
  const Rig& augmented = run.get<Rig>("Sculpt.target");

  const RetargetResult expected = retarget(read_case(sample_root() / "out" / "sample"));
  EXPECT_EQ(augmented.shape_names, expected.target.shape_names);
  ASSERT_EQ(weights.W.rows(), expected.weights.W.rows());
  ASSERT_EQ(weights.W.cols(), expected.weights.W.cols());
  EXPECT_EQ(weights.W, expected.weights.W);  // the same stages: bit-identical
  ASSERT_EQ(report.result.frames.size(), expected.frames.size());
  for (size_t f = 0; f < expected.frames.size(); ++f) {
    EXPECT_DOUBLE_EQ(report.result.frames[f].marker_final.rms, expected.frames[f].marker_final.rms);
    EXPECT_DOUBLE_EQ(report.result.frames[f].marker_base.rms, expected.frames[f].marker_base.rms);
    ASSERT_TRUE(report.result.frames[f].surface_final.has_value());
    EXPECT_DOUBLE_EQ(report.result.frames[f].surface_final->rms,
                     expected.frames[f].surface_final->rms);
  }
  EXPECT_TRUE(report.result.has_truth);
  EXPECT_EQ(report.result.added.size(), expected.added.size());
}

// The sample as a marker capture with head motion (case folder `dir`), and markers on the nose
// bridge, eye corners and temples to take the head motion out by.
const char* const kSampleStableMarkers =
    "nose_bridge,eye_corner_inner_L,eye_corner_inner_R,temple_L,temple_R,forehead_center";
fs::path write_sample_capture(const fs::path& dir) {
  write_case(dir, testing::marker_capture(read_case(sample_root() / "out" / "sample")));
  return dir;
}

// The mocap preset: one TPS Match feeding a rigid and an expression-aware branch, Choose Retarget
// keeping the one core's retarget() keeps, bit for bit, and naming it.
TEST(NodesPipeline, MocapPresetReproducesCoreRetargetsChoice) {
  const fs::path dir = write_sample_capture(sample_root() / "out" / "capture");
  const std::unique_ptr<graph::Graph> preset = load_sample_preset("mocap_retarget.json");
  graph::Graph& g = *preset;
  graph::Cache cache;
  graph::Evaluator evaluator(g, cache);
  g.set_exposed("source_animation", (dir / "source" / "markers.csv").string());
  g.set_exposed("target_rig", (dir / "target").string());
  g.set_exposed("markers", (dir / "markers.json").string());
  g.set_exposed("regions", (dir / "regions.json").string());
  g.set_exposed("truth", (dir / "truth").string());
  g.set_exposed("stable_markers", std::string(kSampleStableMarkers));
  auto get = [&](const std::string& plug) {
    const graph::EvalResult r = evaluator.evaluate(g.plug(plug));
    EXPECT_TRUE(r.ok()) << r.error;
    return r.value;
  };
  const auto report = get("Choose.report");
  const auto weights = get("Choose.weights");
  const auto& chosen = *graph::value_if<nodes::RetargetReport>(*report);

  RetargetOptions o;
  o.stable_markers = std::get<std::vector<std::string>>(
      nodes::to_option_value(std::string(kSampleStableMarkers), OptionKind::Names));
  const RetargetResult expected = retarget(read_case(dir), o);
  ASSERT_TRUE(expected.choice.has_value());
  ASSERT_TRUE(chosen.result.choice.has_value());
  EXPECT_EQ(chosen.result.choice->held_out, expected.choice->held_out);
  EXPECT_EQ(chosen.result.choice->chosen_name(), expected.choice->chosen_name());
  EXPECT_EQ(graph::value_if<Weights>(*weights)->W, expected.weights.W);
  // The kept branch's own values pass through untouched.
  const std::string branch = expected.choice->chosen == 1 ? "Expression" : "";
  EXPECT_EQ(weights.get(), get(branch + "FinalSolve.weights").get());

  // Without stable markers there is nothing to choose: both branches are the same retarget.
  g.set_exposed("stable_markers", std::string());
  const auto& same = *graph::value_if<nodes::RetargetReport>(*get("Choose.report"));
  ASSERT_TRUE(same.result.choice.has_value());
  EXPECT_EQ(same.result.choice->held_out[0].second, same.result.choice->held_out[1].second);
  EXPECT_EQ(same.result.choice->chosen, 0);
}

TEST(NodesPipeline, DenseGraphReproducesCoreRetarget) {
  SampleRun run;
  run.graph->set_exposed("residuals", std::string("dense"));
  const Weights& weights = run.get<Weights>("FinalSolve.weights");
  RetargetOptions o;
  o.residuals = ResidualMode::Dense;
  const RetargetResult expected = retarget(read_case(sample_root() / "out" / "sample"), o);
  EXPECT_EQ(weights.shape_names, expected.weights.shape_names);
  EXPECT_EQ(weights.W, expected.weights.W);
}

// The sample's markers as a noisy capture of a performance 4× slower (frames linearly
// interpolated; frame 0 its neutral), without truth, as a case folder of its own.
fs::path noisy_marker_capture_root() {
  RetargetCase c = read_case(sample_root() / "out" / "sample");
  const std::vector<int> rows = c.markers.source_vertices();
  auto at_markers = [&](const Positions& frame) {
    Positions P(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t i = 0; i < rows.size(); ++i)
      P.row(static_cast<Eigen::Index>(i)) = frame.row(rows[i]);
    return P;
  };
  Animation capture;
  capture.kind = Animation::Kind::MarkersOnly;
  capture.fps = c.source.fps;
  for (const Marker& m : c.markers.markers) capture.marker_names.push_back(m.name);
  constexpr int kSlower = 4;
  for (size_t f = 0; f + 1 < c.source.frames.size(); ++f)
    for (int i = 0; i < kSlower; ++i) {
      const double t = double(i) / kSlower;
      capture.frames.push_back(
          at_markers((1 - t) * c.source.frames[f] + t * c.source.frames[f + 1]));
      capture.frame_numbers.push_back(static_cast<int>(capture.frames.size()));
    }
  double motion = 0;  // mean square of the markers' motion from frame 0
  for (const Positions& P : capture.frames)
    motion += (P - capture.frames.front()).squaredNorm() / double(P.size() * capture.frames.size());
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.3 * std::sqrt(motion));
  for (Positions& P : capture.frames)
    P += Positions::NullaryExpr(P.rows(), 3, [&] { return noise(rng); });
  for (Marker& m : c.markers.markers) {
    m.source_marker = m.name;
    m.source_vertex = -1;
  }
  c.source = std::move(capture);
  c.source_neutral.reset();
  c.truth.reset();
  const fs::path root = sample_root() / "capture";
  write_case(root / "out" / "sample", c);
  fs::create_directories(root / "samples");
  return root;
}

// A marker-only source with the default auto smoothing: the base NNLS Solve chooses the cutoff,
// Shell Sculpt and the final solve take it with the weights, and the graph gives what retarget()
// gives, bit for bit, at the same nonzero cutoff.
TEST(NodesPipeline, MarkerOnlyGraphSmoothsAtTheCutoffCoreChooses) {
  const fs::path root = noisy_marker_capture_root();
  auto g = load_sample_preset("supplemental_retarget.json", root);
  g->remove_node(g->id("SourceNeutral"));  // a capture has none: its frame 0 is the neutral
  g->set_exposed("source_animation", case_source_animation(root / "out" / "sample").string());
  graph::Cache cache;
  graph::Evaluator evaluator(*g, cache);
  const graph::EvalResult final_weights = evaluator.evaluate(g->plug("FinalSolve.weights"));
  ASSERT_TRUE(final_weights.ok()) << final_weights.error;
  const Weights& weights = *graph::value_if<Weights>(*final_weights.value);
  const RetargetResult expected = retarget(read_case(root / "out" / "sample"));
  EXPECT_GT(expected.weights.smoothing_hz, 0);
  EXPECT_EQ(weights.smoothing_hz, expected.weights.smoothing_hz);
  EXPECT_EQ(weights.shape_names, expected.weights.shape_names);
  EXPECT_EQ(weights.W, expected.weights.W);
  const graph::EvalResult report = evaluator.evaluate(g->plug("Report.report"));
  ASSERT_TRUE(report.ok()) << report.error;
  const auto& frames = graph::value_if<nodes::RetargetReport>(*report.value)->result.frames;
  ASSERT_EQ(frames.size(), expected.frames.size());
  for (size_t f = 0; f < frames.size(); ++f)
    EXPECT_DOUBLE_EQ(frames[f].held_out_final, expected.frames[f].held_out_final) << f;
}

// NNLS Solve's dense fit with a dense_mask file: unit weights are the plain fit, other weights
// the fit core's solve_dense_weights makes with them, and a bad file is named with the parameter.
TEST(NodesPipeline, DenseMaskWeightsTheDenseFit) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  g.set_exposed("residuals", std::string("dense"));
  const Eigen::MatrixXd plain = run.get<Weights>("FinalSolve.weights").W;
  const Rig target = run.get<Rig>("Sculpt.target");
  const fs::path file = sample_root() / "out" / "face.mask";
  write_vertex_mask(file, Eigen::VectorXd::Ones(target.num_vertices()));
  g.set_param(g.id("FinalSolve"), "dense_mask", file.string());
  EXPECT_EQ(run.get<Weights>("FinalSolve.weights").W, plain);

  // Half the face left out, the rest weighted unevenly.
  Eigen::VectorXd mask(target.num_vertices());
  for (Eigen::Index v = 0; v < mask.size(); ++v) mask[v] = v % 2 ? 0.0 : 1.0 + (v % 5) * 0.25;
  write_vertex_mask(file, mask);
  g.refresh_files();
  const Eigen::MatrixXd masked = run.get<Weights>("FinalSolve.weights").W;
  const auto& match = run.get<ProportionMatch>("Match.warp");
  const Rig deformed = run.get<Rig>("Sculpt.deformed");
  const auto& info = run.get<nodes::SupplementInfo>("Sculpt.supplement");
  DenseSource dense = dense_source(match, target, deformed);
  dense.vertex_weights = mask;
  const Eigen::MatrixXd expected = solve_dense_weights(
      dense, match, deformed,
      assign_shapes_to_regions(deformed, match.marker_vertices, match.regions,
                               RetargetOptions{}.shared_region_fraction),
      weight_solve_options(RetargetOptions{}, match), info.options.dense_marker_slack);
  EXPECT_EQ(masked, expected);
  // The sample's rig nearly makes its source's motion, so any mask moves the weights a little
  // (4e-7 here); core's test shows the weighting itself.
  EXPECT_GT((masked - plain).cwiseAbs().maxCoeff(), 0.0);

  write_vertex_mask(file, Eigen::VectorXd::Ones(target.num_vertices() - 1));
  g.refresh_files();
  const graph::EvalResult r = run.evaluator.evaluate(g.plug("FinalSolve.weights"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.failed_node, "FinalSolve");
  EXPECT_NE(r.cause.find("parameter 'dense_mask'"), std::string::npos) << r.cause;
  EXPECT_NE(r.cause.find("face.mask"), std::string::npos) << r.cause;

  // A marker fit asked for by name has no vertices to weigh: the mask is an error there.
  write_vertex_mask(file, mask);
  g.refresh_files();
  g.set_param(g.id("FinalSolve"), "fit", std::string("markers"));
  const graph::EvalResult markers = run.evaluator.evaluate(g.plug("FinalSolve.weights"));
  ASSERT_FALSE(markers.ok());
  EXPECT_EQ(markers.failed_node, "FinalSolve");
  EXPECT_NE(markers.cause.find("parameter 'dense_mask': fit = markers"), std::string::npos)
      << markers.cause;
  fs::remove(file);
}

// Greedy's re-solves keep the dense fit's normal equations up to date shape by shape: with a
// mask they are the masked ones (unit weights: the plain sculpt, bit for bit), so the fit each
// added shape is sculpted against, and with it the shape, follows the mask. The marker-error limit
// is lifted (dense_marker_slack): at its default of 0 it holds the frames greedy picks (the
// worst) at the marker fit, where no mask applies, and the sample's shapes do not move.
TEST(NodesPipeline, GreedyReSolvesWeighTheDenseMask) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  g.set_exposed("residuals", std::string("dense"));
  g.set_exposed("strategy", std::string("greedy"));
  g.set_exposed("max_new_shapes", std::int64_t{3});
  g.set_param(g.id("Sculpt"), "dense_marker_slack", 1e9);
  const Rig plain = run.get<Rig>("Sculpt.deformed");
  const int base_shapes = run.get<Rig>("Match.deformed").num_shapes();
  ASSERT_GT(plain.num_shapes(), base_shapes);
  const fs::path file = sample_root() / "out" / "greedy.mask";
  write_vertex_mask(file, Eigen::VectorXd::Ones(plain.num_vertices()));
  g.set_param(g.id("Sculpt"), "dense_mask", file.string());
  const Rig unit = run.get<Rig>("Sculpt.deformed");
  EXPECT_EQ(unit.shape_names, plain.shape_names);
  EXPECT_EQ(unit.deltas, plain.deltas);

  Eigen::VectorXd mask(plain.num_vertices());
  for (Eigen::Index v = 0; v < mask.size(); ++v) mask[v] = v % 3 ? 1.0 : 0.0;
  write_vertex_mask(file, mask);
  g.refresh_files();
  const Rig masked = run.get<Rig>("Sculpt.deformed");
  ASSERT_GT(masked.num_shapes(), base_shapes);
  for (int k = 0; k < base_shapes; ++k)  // the rig's own shapes are untouched
    EXPECT_EQ(masked.deltas[static_cast<size_t>(k)], plain.deltas[static_cast<size_t>(k)]);
  double moved = 0;
  for (int k = base_shapes; k < std::min(masked.num_shapes(), plain.num_shapes()); ++k)
    moved = std::max(moved,
                     (masked.deltas[static_cast<size_t>(k)] - plain.deltas[static_cast<size_t>(k)])
                         .cwiseAbs()
                         .maxCoeff());
  EXPECT_TRUE(moved > 1e-9 || masked.shape_names != plain.shape_names) << moved;
  fs::remove(file);
}

TEST(NodesPipeline, EveryStrategyReproducesCoreRetarget) {
  const RetargetCase c = read_case(sample_root() / "out" / "sample");
  for (const char* strategy : {"none", "greedy", "clustered"}) {
    SampleRun run;
    run.graph->set_exposed("strategy", std::string(strategy));
    run.graph->set_exposed("max_new_shapes", std::int64_t{3});
    RetargetOptions o;
    o.strategy = parse_strategy(strategy, "strategy");
    o.max_new_shapes = 3;
    const RetargetResult expected = retarget(c, o);
    const Weights& weights = run.get<Weights>("FinalSolve.weights");
    EXPECT_EQ(weights.shape_names, expected.weights.shape_names) << strategy;
    EXPECT_EQ(weights.W, expected.weights.W) << strategy;
  }
}

TEST(NodesPipeline, EachNodeOnTheSample) {
  SampleRun run;
  const Mesh& neutral = run.get<Mesh>("SourceNeutral.mesh");
  const Animation& source = run.get<Animation>("SourceAnimation.animation");
  const Rig& rig = run.get<Rig>("TargetRig.rig");
  const auto& markers = run.get<nodes::CaseMarkers>("Markers.markers");
  EXPECT_EQ(source.num_frames(), testing::kSampleFrames);
  EXPECT_EQ(source.points_per_frame(), neutral.num_vertices());
  EXPECT_EQ(rig.num_shapes(), 14);
  EXPECT_EQ(markers.markers.size(), 54);
  EXPECT_EQ(static_cast<int>(markers.regions.vertex_region.size()), rig.num_vertices());

  const auto& match = run.get<ProportionMatch>("Match.warp");
  const Rig& deformed = run.get<Rig>("Match.deformed");
  EXPECT_EQ(match.num_frames(), testing::kSampleFrames);
  EXPECT_EQ(deformed.shape_names, rig.shape_names);
  // The warp maps the target's markers onto the source's (λ = 0 interpolates).
  const Positions warped = apply_tps(match.warp, match.warp.sources());
  EXPECT_LT((warped - match.source_points.neutral).cwiseAbs().maxCoeff(), 1e-9);

  const auto& spaces = run.get<nodes::ExpressionSpaces>("Compare.spaces");
  ASSERT_EQ(spaces.regions.size(), 2u);
  EXPECT_EQ(spaces.regions[0].region, "upper");

  const Weights& base = run.get<Weights>("BaseSolve.weights");
  EXPECT_EQ(base.num_frames(), testing::kSampleFrames);
  EXPECT_EQ(base.shape_names, rig.shape_names);
  EXPECT_GE(base.W.minCoeff(), 0.0);
  EXPECT_LE(base.W.maxCoeff(), 1.0);

  const Rig& augmented = run.get<Rig>("Sculpt.target");
  const auto& supplement = run.get<nodes::SupplementInfo>("Sculpt.supplement");
  EXPECT_EQ(augmented.num_shapes(), rig.num_shapes() + static_cast<int>(supplement.added.size()));

  const auto& report = run.get<nodes::RetargetReport>("Report.report");
  const ErrorSummary before = summarize(report.result, ErrorKind::MarkerBase);
  const ErrorSummary after = summarize(report.result, ErrorKind::MarkerFinal);
  EXPECT_LE(after.mean, before.mean);
}

TEST(NodesPipeline, ApplyWeightsAndSubdivide) {
  SampleRun run;
  const Rig& rig = run.get<Rig>("Sculpt.target");
  const Weights& weights = run.get<Weights>("FinalSolve.weights");
  graph::Graph& g = *run.graph;
  const graph::NodeId apply = g.add_node(nodes::kApplyWeights, "Apply");
  g.connect(g.plug("Sculpt.target"), {apply, "rig"});
  g.connect(g.plug("FinalSolve.weights"), {apply, "weights"});
  const Animation& frames = run.get<Animation>("Apply.animation");
  ASSERT_EQ(frames.num_frames(), weights.num_frames());
  EXPECT_EQ(frames.frames[3], rig.evaluate(weights.W.row(3).transpose()));

  // Export per frame and per shape: OBJs that read back exactly.
  const fs::path out = sample_root() / "export_obj";
  const graph::NodeId per_frame = g.add_node(nodes::kExport, "ExportFrames");
  g.set_param(per_frame, "format", std::string("obj_frames"));
  g.set_param(per_frame, "path", (out / "frames").string());
  g.connect(g.plug("Sculpt.target"), {per_frame, "rig"});
  g.connect(g.plug("Apply.animation"), {per_frame, "animation"});
  run.get<std::string>("ExportFrames.path");
  const Animation back = read_obj_sequence(out / "frames");
  EXPECT_EQ(back.frame_numbers, frames.frame_numbers);
  EXPECT_EQ(back.frames[3], frames.frames[3]);
  g.set_param(g.id("ExportShapes"), "path", (out / "rig").string());
  run.get<std::string>("ExportShapes.path");
  EXPECT_EQ(read_rig(out / "rig").shape_names.size(), rig.shape_names.size());

  const graph::NodeId sub = g.add_node(nodes::kSubdivide, "Sub");
  g.connect(g.plug("TargetRig.rig"), {sub, "rig"});
  const Rig& base = run.get<Rig>("TargetRig.rig");
  const Rig& fine = run.get<Rig>("Sub.rig");
  EXPECT_GT(fine.num_vertices(), 3 * base.num_vertices());
  EXPECT_EQ(fine.shape_names, base.shape_names);
  g.set_param(sub, "levels", std::int64_t{0});
  EXPECT_EQ(run.get<Rig>("Sub.rig").num_vertices(), base.num_vertices());
  EXPECT_THROW(g.set_param(sub, "levels", std::int64_t{4}), graph::EditError);
}

// The incremental promise: after a run, a Shell Sculpt edit recomputes Shell Sculpt and what is
// downstream of it, nothing upstream.
TEST(NodesPipeline, SculptEditRecomputesOnlyDownstream) {
  SampleRun run;
  const std::vector<Plug> outputs = {run.graph->plug("Report.report"),
                                     run.graph->plug("FinalSolve.weights")};
  for (const graph::EvalResult& r : run.evaluator.evaluate(outputs)) ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(run.evaluator.counters().computed, 11u);  // every node but the exports

  run.evaluator.reset_counters();
  run.graph->set_param(run.graph->id("Sculpt"), "strategy", std::string("greedy"));
  run.graph->set_param(run.graph->id("Sculpt"), "max_new_shapes", std::int64_t{2});
  for (const graph::EvalResult& r : run.evaluator.evaluate(outputs)) ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(run.evaluator.counters().computed, 3u);  // Sculpt, FinalSolve, Report
  EXPECT_EQ(run.get<nodes::SupplementInfo>("Sculpt.supplement").added.size(), 2u);

  // Nothing changed: nothing recomputes.
  run.evaluator.reset_counters();
  for (const graph::EvalResult& r : run.evaluator.evaluate(outputs)) ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(run.evaluator.counters().computed, 0u);
}

TEST(NodesPipeline, LoadAnimationFramesAndOptional) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  g.set_param(g.id("SourceAnimation"), "frames", std::string("5-9"));
  const Animation& a = run.get<Animation>("SourceAnimation.animation");
  EXPECT_EQ(a.frame_numbers, (std::vector<int>{5, 6, 7, 8, 9}));
  g.set_param(g.id("SourceAnimation"), "frames", std::string("9-5"));
  EXPECT_FALSE(run.evaluator.evaluate(g.plug("SourceAnimation.animation")).ok());
  g.set_param(g.id("Truth"), "path", std::string("no/such/truth"));
  EXPECT_EQ(run.get<ObjSequence>("Truth.frames").num_frames(), 0);
}

// An OBJ sequence with a frame range reads the frames kept only: a damaged file outside the range
// is never opened (a shot's first frames retarget in a fraction of its time and memory), and the
// same range of the whole sequence read gives the same frames.
TEST(NodesPipeline, LoadAnimationReadsOnlyTheKeptFramesOfASequence) {
  const fs::path frames = sample_root() / "out" / "partial_frames";
  fs::remove_all(frames);
  fs::copy(sample_root() / "out" / "sample" / "source" / "frames", frames);
  write_file_atomically(frames / "frame_0030.obj", std::string("v 1 2\n"));
  SampleRun run;
  graph::Graph& g = *run.graph;
  g.set_param(g.id("SourceAnimation"), "path", frames.string());
  g.set_param(g.id("SourceAnimation"), "frames", std::string("5-9"));
  const Animation& kept = run.get<Animation>("SourceAnimation.animation");
  EXPECT_EQ(kept.frame_numbers, (std::vector<int>{5, 6, 7, 8, 9}));
  const Animation whole = read_obj_sequence(sample_root() / "out" / "sample" / "source" / "frames");
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(kept.frames[static_cast<size_t>(i)], whole.frames[static_cast<size_t>(4 + i)]);
  g.set_param(g.id("SourceAnimation"), "frames", std::string());
  const graph::EvalResult all = run.evaluator.evaluate(g.plug("SourceAnimation.animation"));
  ASSERT_FALSE(all.ok());
  EXPECT_NE(all.error.find("frame_0030.obj"), std::string::npos) << all.error;
  fs::remove_all(frames);
}

// Shell Sculpt's dense source feeds the final solve (the preset's Sculpt.dense wire): the weights
// are those the solve makes from its own, bit for bit; the wire only saves making it again.
TEST(NodesPipeline, FinalSolveTakesSculptsDenseSource) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  const Weights shared = run.get<Weights>("FinalSolve.weights");
  EXPECT_FALSE(run.get<DenseSource>("Sculpt.dense").empty());
  g.disconnect(g.plug("FinalSolve.dense"));
  const Weights own = run.get<Weights>("FinalSolve.weights");
  EXPECT_EQ(shared.shape_names, own.shape_names);
  EXPECT_EQ(shared.W, own.W);
  // With marker residuals there is none to share, and the final solve fits the markers.
  g.connect(g.plug("Sculpt.dense"), g.plug("FinalSolve.dense"));
  g.set_exposed("residuals", std::string("markers"));
  EXPECT_TRUE(run.get<DenseSource>("Sculpt.dense").empty());
  EXPECT_TRUE(run.evaluator.evaluate(g.plug("FinalSolve.weights")).ok());
}

// The dense deltas are never stored: their products with a basis, block by block, are those of
// the whole matrix, and the dense fit from the normal equations is the fit of the rows.
TEST(NodesPipeline, DenseSourceProjectsAndFitsAsItsRows) {
  SampleRun run;
  const ProportionMatch& match = run.get<ProportionMatch>("Match.warp");
  const Rig& target = run.get<Rig>("Match.target");
  const Rig& deformed = run.get<Rig>("Match.deformed");
  const DenseSource dense = dense_source(match, target, deformed);
  const Eigen::MatrixXd D = dense.deltas();
  ASSERT_EQ(D.rows(), 3 * target.num_vertices());
  ASSERT_EQ(D.cols(), match.num_frames());
  Eigen::MatrixXd B(D.rows(), deformed.num_shapes());
  for (int k = 0; k < deformed.num_shapes(); ++k)
    B.col(k) =
        Eigen::Map<const Eigen::VectorXd>(deformed.deltas[static_cast<size_t>(k)].data(), B.rows());
  const Eigen::MatrixXd BtD = B.transpose() * D;
  EXPECT_LE((dense.project(B) - BtD).lpNorm<Eigen::Infinity>(),
            1e-12 * BtD.lpNorm<Eigen::Infinity>());
  for (int f : {0, match.num_frames() - 1}) {
    const Positions delta = dense.delta(f);
    EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(delta.data(), delta.size()), D.col(f));
  }
  const WeightSolveOptions options;
  const Eigen::MatrixXd rows = solve_shape_weights(
      B, D, options, resolve_shape_relations(deformed.description, deformed.shape_names));
  EXPECT_LE((solve_dense_weights(dense, deformed, options) - rows).lpNorm<Eigen::Infinity>(), 1e-9);
}

// The warp and the dense source hash their source animation by Load Animation's wire value
// (graph::payload_hash): the same hashes their content gives with the frames hashed again, and
// another source animation changes them and what is keyed by them.
TEST(NodesPipeline, SourceAnimationEditChangesTheWarpAndDenseHashes) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  auto value = [&](const std::string& plug) {
    const graph::EvalResult r = run.evaluator.evaluate(g.plug(plug));
    EXPECT_TRUE(r.ok()) << r.error;
    return r.value;
  };
  const graph::ValuePtr warp = value("Match.warp"), dense = value("Sculpt.dense");
  ProportionMatch match = *graph::value_if<ProportionMatch>(*warp);
  match.source = std::make_shared<const Animation>(*match.source);  // no wire value behind it
  EXPECT_EQ(graph::make_value(std::move(match))->hash(), warp->hash());
  DenseSource own = *graph::value_if<DenseSource>(*dense);
  ASSERT_FALSE(own.empty());
  own.source = std::make_shared<const Animation>(*own.source);
  EXPECT_EQ(graph::make_value(std::move(own))->hash(), dense->hash());

  g.set_param(g.id("SourceAnimation"), "frames", std::string("1-9"));
  run.evaluator.reset_counters();
  EXPECT_NE(value("Match.warp")->hash(), warp->hash());
  EXPECT_NE(value("Sculpt.dense")->hash(), dense->hash());
  EXPECT_EQ(run.evaluator.counters().computed, 5u);  // SourceAnimation to Sculpt
}

// A truth read frame by frame (Open Sequence, the preset's) gives the report a resident one
// (Load Animation) gives, byte for byte.
TEST(NodesPipeline, TruthReadFrameByFrameGivesTheResidentTruthsReport) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  const std::string streamed =
      retarget_report_json(run.get<nodes::RetargetReport>("Report.report").result, {});
  EXPECT_TRUE(run.get<nodes::RetargetReport>("Report.report").result.has_truth);
  const graph::NodeId resident = g.add_node(nodes::kLoadAnimation, "ResidentTruth");
  g.set_param(resident, "path", std::get<std::string>(g.param(g.id("Truth"), "path")));
  g.connect(g.plug("ResidentTruth.animation"), g.plug("Report.truth"));
  EXPECT_FALSE(run.evaluator.evaluate(g.plug("Report.report")).ok()) << "both: refused";
  g.disconnect(g.plug("Report.truth_frames"));
  EXPECT_EQ(retarget_report_json(run.get<nodes::RetargetReport>("Report.report").result, {}),
            streamed);
}

TEST(NodesPipeline, LoadRigDescriptionLimitsTheSolve) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  const Weights base = run.get<Weights>("BaseSolve.weights");
  // The shape the sample drives hardest, capped well under its peak.
  Eigen::Index busiest = 0;
  base.W.colwise().maxCoeff().maxCoeff(&busiest);
  const std::string shape = base.shape_names[static_cast<size_t>(busiest)];
  const double peak = base.W.col(busiest).maxCoeff();
  ASSERT_GT(peak, 0.2);
  const fs::path file = sample_root() / "out" / "limits.rig.json";
  RigDescription d;
  d.shapes[shape] = {0.0, 0.5 * peak, 1.0, 0.0};
  write_rig_description(file, d);
  g.set_param(g.id("TargetRig"), "description", file.string());
  EXPECT_EQ(run.get<Rig>("TargetRig.rig").description, d);
  EXPECT_EQ(run.get<Rig>("Match.deformed").description, d);
  const Weights limited = run.get<Weights>("BaseSolve.weights");
  EXPECT_EQ(limited.W.col(busiest).maxCoeff(), 0.5 * peak);
  EXPECT_LE(limited.W.maxCoeff(), 1.0);

  write_file_atomically(file, std::string("{\"shapes\": {\"noSuchShape\": {\"max\": 2}}}"));
  g.refresh_files();
  const graph::EvalResult r = run.evaluator.evaluate(g.plug("BaseSolve.weights"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.failed_node, "TargetRig");
  EXPECT_NE(r.cause.find("limits.rig.json"), std::string::npos) << r.cause;
  EXPECT_NE(r.cause.find("noSuchShape"), std::string::npos) << r.cause;
}

TEST(NodesPipeline, FailureNamesTheNode) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  g.set_param(g.id("Markers"), "markers", std::string("missing.json"));
  const graph::EvalResult r = run.evaluator.evaluate(g.plug("Report.report"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.failed_node, "Markers");
  EXPECT_NE(r.cause.find("missing.json"), std::string::npos) << r.cause;
  EXPECT_NE(r.error.find("upstream failed"), std::string::npos) << r.error;
}

TEST(NodesPipeline, ExportedGltfReadsBackAsTheRigAndWeights) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  const fs::path out = sample_root() / "export_gltf";
  g.set_param(g.id("ExportRig"), "path", (out / "rig.glb").string());
  g.set_param(g.id("ExportWeights"), "path", (out / "weights.csv").string());
  const Rig& rig = run.get<Rig>("Sculpt.target");
  const Weights& weights = run.get<Weights>("FinalSolve.weights");
  ASSERT_EQ(run.get<std::string>("ExportRig.path"), (out / "rig.glb").string());
  run.get<std::string>("ExportWeights.path");

  const Rig back = read_gltf_rig(out / "rig.glb");
  EXPECT_EQ(back.shape_names, rig.shape_names);
  ASSERT_EQ(back.num_shapes(), rig.num_shapes());
  // glTF stores float32 and a triangulated, possibly re-indexed neutral: compare the shapes'
  // largest displacement, which does not depend on vertex order.
  for (int k = 0; k < rig.num_shapes(); ++k)
    EXPECT_NEAR(back.deltas[k].rowwise().norm().maxCoeff(),
                rig.deltas[k].rowwise().norm().maxCoeff(), 1e-5)
        << rig.shape_names[k];
  const Weights w = read_gltf_weights(out / "rig.glb", 30.0);
  EXPECT_EQ(w.shape_names, weights.shape_names);
  ASSERT_EQ(w.W.rows(), weights.W.rows());
  EXPECT_LT((w.W - weights.W).cwiseAbs().maxCoeff(), 1e-6);
  const Weights csv = read_weights_csv(out / "weights.csv");
  EXPECT_EQ(csv.W, weights.W);
  // Written atomically: no temporary files are left beside the outputs.
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// The interchange formats (docs/interchange.md) through the Export node, on the sample's
// supplemental rig: rig.fbx read back by the FBX reader, the ARKit CSV by the capture reader
// (with the warning naming the shapes ARKit cannot carry), the .anim file's curve names.
TEST(NodesPipeline, InterchangeExportsReadBack) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  const fs::path out = sample_root() / "export_interchange";
  g.set_param(g.id("ExportRigFbx"), "path", (out / "rig.fbx").string());
  const Rig& rig = run.get<Rig>("Sculpt.target");
  const Weights& weights = run.get<Weights>("FinalSolve.weights");
  ASSERT_EQ(run.get<std::string>("ExportRigFbx.path"), (out / "rig.fbx").string());
  const Rig fbx = read_rig(out / "rig.fbx");
  EXPECT_EQ(fbx.shape_names, rig.shape_names);
  EXPECT_EQ(fbx.num_vertices(), rig.num_vertices());

  const graph::NodeId exporter = g.id("ExportWeights");
  g.set_param(exporter, "format", std::string("arkit_csv"));
  g.set_param(exporter, "path", (out / "arkit.csv").string());
  ::testing::internal::CaptureStderr();
  run.get<std::string>("ExportWeights.path");
  const std::string warning = ::testing::internal::GetCapturedStderr();
  const Capture arkit = read_capture_csv(out / "arkit.csv");
  EXPECT_EQ(arkit.weights.num_shapes(), 52 + 9);
  const MappedWeights back = map_weights_to_rig(arkit.weights, rig.shape_names, {}, "arkit.csv");
  int supplemental = 0;
  for (int k = 0; k < rig.num_shapes(); ++k) {
    const std::string& name = rig.shape_names[static_cast<size_t>(k)];
    if (std::find(back.undriven_shapes.begin(), back.undriven_shapes.end(), name) !=
        back.undriven_shapes.end()) {
      EXPECT_NE(warning.find(name), std::string::npos) << name << " not in: " << warning;
      supplemental += name.starts_with("supp_");
    } else if (!name.starts_with("browInnerUp") && !name.starts_with("cheekPuff")) {
      EXPECT_EQ(back.weights.W.col(k), weights.W.col(weights.find_shape(name))) << name;
    }
  }
  EXPECT_GT(supplemental, 0) << "the sample adds shapes ARKit has no channel for";
  EXPECT_NE(warning.find("ARKit has no channel for"), std::string::npos) << warning;

  g.set_param(exporter, "format", std::string("maya_anim"));
  g.set_param(exporter, "path", (out / "weights.anim").string());
  run.get<std::string>("ExportWeights.path");
  const std::string anim = read_file(out / "weights.anim");
  for (const std::string& name : weights.shape_names)
    EXPECT_NE(anim.find("anim weight." + name + " " + name + " blendShape1 "), std::string::npos)
        << name;
}

// Every export format that writes glTF, on the sample's supplemental rig: 0 errors from the
// Khronos validator (tests/support/gltf_validator.hpp).
TEST(NodesPipeline, ExportedGltfPassesTheKhronosValidator) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  const fs::path out = sample_root() / "export_validated";
  g.set_param(g.id("ExportRig"), "path", (out / "rig.glb").string());
  run.get<std::string>("ExportRig.path");
  g.set_param(g.id("ExportRig"), "path", (out / "rig.gltf").string());
  run.get<std::string>("ExportRig.path");
  FG_EXPECT_GLTF_VALID({out / "rig.glb", out / "rig.gltf"});
}

TEST(NodesPipeline, ExportFailureKeepsEarlierFile) {
  SampleRun run;
  graph::Graph& g = *run.graph;
  const fs::path out = sample_root() / "export_fail";
  g.set_param(g.id("ExportReport"), "path", (out / "report.json").string());
  run.get<std::string>("ExportReport.path");
  const std::string before = read_file(out / "report.json");
  EXPECT_NE(before.find("\"summary\""), std::string::npos);
  // A folder where the file should go: the rename fails and the folder is left as it was.
  g.set_param(g.id("ExportReport"), "path", (out / "taken").string());
  fs::create_directories(out / "taken" / "inside");
  EXPECT_FALSE(run.evaluator.evaluate(g.plug("ExportReport.path")).ok());
  EXPECT_TRUE(fs::is_directory(out / "taken" / "inside"));
  EXPECT_EQ(read_file(out / "report.json"), before);
}

}  // namespace
}  // namespace fg
