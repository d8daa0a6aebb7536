// The paper's pipeline as nodes, one per stage of core/retarget_stages.hpp: TPS Match, PCA
// Compare, NNLS Solve, Shell Sculpt, Apply Weights, Error Report.

#include "core/error.hpp"
#include "core/io/vertex_mask.hpp"
#include "core/region_assignment.hpp"
#include "core/retarget_options.hpp"
#include "core/retarget_stages.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"
#include "nodes/option_params.hpp"
#include "nodes/port_names.hpp"

namespace fg::nodes {
namespace {

using graph::ComputeContext;
using graph::ParamSpec;

// The parameters of the options `stages` read (core/retarget_options.hpp), in table order.
std::vector<ParamSpec> option_params(std::initializer_list<RetargetStage> stages) {
  std::vector<ParamSpec> specs;
  for (RetargetStage stage : stages)
    for (const RetargetOption& d : retarget_option_table())
      if (d.group == stage) specs.push_back(option_param_spec(d));
  return specs;
}

// The dense fit's vertex weights from the dense_mask parameter (#Vt of `target`; empty: none).
Eigen::VectorXd read_dense_mask(const RetargetOptions& o, const Rig& target) {
  if (o.dense_mask.path.empty()) return {};
  try {
    return read_vertex_mask(o.dense_mask.path, target.num_vertices());
  } catch (const InputError& e) {
    throw InputError(std::string("parameter 'dense_mask': ") + e.what());
  }
}

// The options `stages` read, from the node's parameters (declared by option_params); the others
// keep their defaults.
RetargetOptions read_options(const ComputeContext& ctx,
                             std::initializer_list<RetargetStage> stages) {
  RetargetOptions o;
  for (RetargetStage stage : stages)
    for (const RetargetOption& d : retarget_option_table())
      if (d.group == stage) d.set(o, to_option_value(ctx.param(d.name), d.kind));
  return o;
}

// The weights on input `port` in the shape order of `rig` (weights_in_rig_order); a column the
// rig lacks is an error naming the port.
Eigen::MatrixXd weights_for_rig(const Weights& w, const Rig& rig, const std::string& port) {
  try {
    return weights_in_rig_order(w, rig, "");
  } catch (const InputError& e) {
    throw graph::PortError(port, e.what());
  }
}

class TpsMatch final : public graph::Node {
 public:
  TpsMatch() {
    add_input<Rig>(port::target, "the target rig");
    add_input<CaseMarkers>(port::markers, "marker correspondences (and target regions)");
    add_input<Animation>(port::source, "the source animation (full mesh or mocap markers)");
    add_input<Mesh>(port::source_neutral, "the source rest pose; without it frame neutral_frame")
        .optional = true;
    add_input<Animation>(
        port::neutral_capture,
        "mocap: a separate neutral capture (instead of frame neutral_frame); a take of several "
        "frames is rigidly aligned and averaged")
        .optional = true;
    add_output<ProportionMatch>(port::warp,
                                "the TPS (target neutral → source neutral) and the source at the "
                                "markers, shared by the later stages");
    add_output<Rig>(port::target, "the target rig with its per-vertex regions");
    add_output<Rig>(port::deformed, "the target rig warped to the source's proportions");
    for (ParamSpec& spec : option_params({RetargetStage::Match})) add_param(std::move(spec));
  }
  void compute(ComputeContext& ctx) const override {
    const CaseMarkers& markers = ctx.input_as<CaseMarkers>(port::markers);
    Rig target = ctx.input_as<Rig>(port::target);
    if (!markers.regions.empty()) target.regions = markers.regions;
    const RetargetOptions o = read_options(ctx, {RetargetStage::Match});
    SourceMarkerOptions so = source_marker_options(o);
    if (ctx.has_input(port::neutral_capture))
      so.neutral_markers = neutral_capture_markers(ctx.input_as<Animation>(port::neutral_capture),
                                                   markers.markers, "input neutral_capture");
    std::optional<Mesh> neutral;
    if (ctx.has_input(port::source_neutral)) neutral = ctx.input_as<Mesh>(port::source_neutral);
    ProportionMatch match =
        match_proportions(target, markers.markers, ctx.shared_input<Animation>(port::source),
                          std::move(neutral), so, o.tps);
    Rig labelled = with_match_regions(std::move(target), match);
    ctx.output(port::deformed, deform_rig(match, labelled));
    ctx.output(port::target, std::move(labelled));
    ctx.output(port::warp, std::move(match));
  }
};

class PcaCompare final : public graph::Node {
 public:
  PcaCompare() {
    add_input<ProportionMatch>(port::warp, "from TPS Match");
    add_input<Rig>(port::deformed, "the deformed target rig");
    add_output<ExpressionSpaces>(port::spaces, "per region: axes, ranges, problematic frames");
    for (ParamSpec& spec : option_params({RetargetStage::Compare})) add_param(std::move(spec));
  }
  void compute(ComputeContext& ctx) const override {
    ExpressionSpaces out;
    out.variance_kept = read_options(ctx, {RetargetStage::Compare}).variance_kept;
    out.regions = compare_region_spaces(ctx.input_as<ProportionMatch>(port::warp),
                                        ctx.input_as<Rig>(port::deformed), out.variance_kept);
    ctx.output(port::spaces, std::move(out));
  }
};

class NnlsSolve final : public graph::Node {
 public:
  NnlsSolve() {
    add_input<ProportionMatch>(port::warp, "from TPS Match");
    add_input<Rig>(port::deformed, "the deformed target rig (base or augmented)");
    add_input<Rig>(port::target, "the target rig (needed by a dense fit)").optional = true;
    add_input<SupplementInfo>(port::supplement,
                              "Shell Sculpt's result: fit = auto follows its options")
        .optional = true;
    add_input<DenseSource>(port::dense,
                           "Shell Sculpt's dense source, so that a dense fit does not make it "
                           "again (unwired or empty: made here)")
        .optional = true;
    add_output<Weights>(port::weights,
                        "one row per frame, named after the rig's shapes, within their limits "
                        "([0, 1] unless the rig's description says otherwise)");
    for (ParamSpec& spec : option_params({RetargetStage::Solve})) add_param(std::move(spec));
    add_param(ParamSpec::choice("fit", {"auto", "markers", "dense"}, "auto")
                  .describe("markers: fit the marker motion (the paper); dense: fit every target "
                            "vertex against the source's motion at its corresponding point; auto: "
                            "dense after a Shell Sculpt with dense residuals and dense_fit, else "
                            "markers (as core's retarget())"));
  }
  void compute(ComputeContext& ctx) const override {
    const ProportionMatch& match = ctx.input_as<ProportionMatch>(port::warp);
    const Rig& deformed = ctx.input_as<Rig>(port::deformed);
    RetargetOptions o = read_options(ctx, {RetargetStage::Solve});
    Eigen::MatrixXd W;
    const auto shape_regions = assign_shapes_to_regions(deformed, match.marker_vertices,
                                                        match.regions, o.shared_region_fraction);
    o.smoothing_hz = smoothing_cutoff(ctx, match, deformed, shape_regions, o);
    if (dense_fit(ctx)) {
      if (!ctx.has_input(port::target))
        throw graph::PortError(port::target, "fit = dense needs it");
      // The marker error stays within Shell Sculpt's dense_marker_slack of the marker fit's.
      const double slack =
          ctx.has_input(port::supplement)
              ? ctx.input_as<SupplementInfo>(port::supplement).options.dense_marker_slack
              : RetargetOptions{}.dense_marker_slack;
      // Shell Sculpt's dense source when wired (the same deltas), with this node's own mask:
      // copied only where the masks differ.
      std::shared_ptr<const DenseSource> dense = dense_input(ctx, match, deformed);
      Eigen::VectorXd mask = read_dense_mask(o, ctx.input_as<Rig>(port::target));
      if (mask.size() != dense->vertex_weights.size() || mask != dense->vertex_weights) {
        auto masked = std::make_shared<DenseSource>(*dense);
        masked->vertex_weights = std::move(mask);
        dense = std::move(masked);
      }
      W = solve_dense_weights(*dense, match, deformed, shape_regions,
                              weight_solve_options(o, match), slack);
    } else {
      // An explicit marker fit with a mask asks for something that cannot happen; with fit = auto
      // the mask applies whenever the fit turns out dense (as its description says).
      if (!o.dense_mask.path.empty() && ctx.param_as<std::string>("fit") == "markers")
        throw InputError(
            "parameter 'dense_mask': fit = markers fits the marker motion, where a "
            "vertex mask does not apply (clear dense_mask or set fit to dense)");
      W = solve_marker_weights(match, deformed, shape_regions, weight_solve_options(o, match));
    }
    Weights weights = make_weights(deformed, match.frame_numbers(), W);
    weights.smoothing_hz = o.smoothing_hz;
    ctx.output(port::weights, std::move(weights));
  }

 private:
  // smoothing_hz made concrete: auto after a Shell Sculpt takes the cutoff it ran with (the base
  // solve's, as retarget() chooses once); otherwise this solve chooses on its own rig.
  static double smoothing_cutoff(const ComputeContext& ctx, const ProportionMatch& match,
                                 const Rig& deformed,
                                 const std::vector<std::vector<int>>& shape_regions,
                                 const RetargetOptions& o) {
    if (o.smoothing_hz == kAutoSmoothing && ctx.has_input(port::supplement))
      return ctx.input_as<SupplementInfo>(port::supplement).options.smoothing_hz;
    return resolve_smoothing_cutoff(match, deformed, shape_regions, o).hz;
  }
  static bool dense_fit(const ComputeContext& ctx) {
    const std::string& fit = ctx.param_as<std::string>("fit");
    if (fit != "auto") return fit == "dense";
    if (!ctx.has_input(port::supplement)) return false;
    const RetargetOptions& o = ctx.input_as<SupplementInfo>(port::supplement).options;
    return o.residuals == ResidualMode::Dense && o.dense_fit;
  }
  // The wired dense source, or one made from the match and the target rig.
  static std::shared_ptr<const DenseSource> dense_input(const ComputeContext& ctx,
                                                        const ProportionMatch& match,
                                                        const Rig& deformed) {
    if (ctx.has_input(port::dense) && !ctx.input_as<DenseSource>(port::dense).empty()) {
      auto wired = ctx.shared_input<DenseSource>(port::dense);
      if (wired->rows() != 3 * static_cast<Eigen::Index>(deformed.num_vertices()))
        throw graph::PortError(port::dense, "it is for another rig (" +
                                                std::to_string(wired->rows() / 3) + " vertices)");
      return wired;
    }
    return std::make_shared<const DenseSource>(
        dense_source(match, ctx.input_as<Rig>(port::target), deformed));
  }
};

class ShellSculpt final : public graph::Node {
 public:
  ShellSculpt() {
    add_input<ProportionMatch>(port::warp, "from TPS Match");
    add_input<Rig>(port::target, "the target rig with regions (TPS Match.target)");
    add_input<Rig>(port::deformed, "its deformed twin (TPS Match.deformed)");
    add_input<ExpressionSpaces>(port::spaces, "problematic frames (PCA Compare)");
    add_input<Weights>(port::weights, "base weights (NNLS Solve on the deformed rig)");
    add_output<Rig>(port::target, "the target rig with the supplemental shapes appended");
    add_output<Rig>(port::deformed, "its deformed twin, same shape order");
    add_output<SupplementInfo>(port::supplement, "the shapes added (for Error Report)");
    add_output<DenseSource>(port::dense,
                            "with dense residuals, the dense source it sculpted from, for the "
                            "final NNLS Solve's dense fit (else empty)");
    for (ParamSpec& spec : option_params({RetargetStage::Sculpt, RetargetStage::Solve}))
      add_param(std::move(spec));
  }
  void compute(ComputeContext& ctx) const override {
    const ProportionMatch& match = ctx.input_as<ProportionMatch>(port::warp);
    const Rig& target = ctx.input_as<Rig>(port::target);
    const Rig& deformed = ctx.input_as<Rig>(port::deformed);
    RetargetOptions o = read_options(ctx, {RetargetStage::Sculpt, RetargetStage::Solve});
    o.tps.regularization = match.warp.regularization;
    // Auto smoothing: the base solve's cutoff (0 for weights that do not say, e.g. read from CSV).
    if (o.smoothing_hz == kAutoSmoothing)
      o.smoothing_hz = ctx.input_as<Weights>(port::weights).smoothing_hz;
    // Concrete from here on, so NNLS Solve's fit = auto and the report see what ran.
    o.residuals = resolve_residual_mode(match, target, o.residuals);
    o.strategy = resolve_strategy(o.strategy, o.residuals);
    std::optional<DenseSource> dense;
    if (o.residuals == ResidualMode::Dense) {
      dense = dense_source(match, target, deformed);
      dense->vertex_weights = read_dense_mask(o, target);
    }
    const Eigen::MatrixXd W_base =
        weights_for_rig(ctx.input_as<Weights>(port::weights), deformed, port::weights);
    Supplement s = add_supplemental_shapes(
        match, target, deformed,
        assign_shapes_to_regions(deformed, match.marker_vertices, match.regions,
                                 o.shared_region_fraction),
        ctx.input_as<ExpressionSpaces>(port::spaces).regions, W_base, o, dense ? &*dense : nullptr);
    ctx.output(port::target, std::move(s.target));
    ctx.output(port::deformed, std::move(s.deformed));
    ctx.output(port::supplement, SupplementInfo{std::move(s.added), o});
    ctx.output(port::dense, dense ? std::move(*dense) : DenseSource{});
  }
};

class ApplyWeights final : public graph::Node {
 public:
  ApplyWeights() {
    add_input<Rig>(port::rig, "the rig to pose");
    add_input<Weights>(port::weights, "weights, columns matched to the rig's shapes by name");
    add_output<Animation>(port::animation, "one full-mesh frame per weights row");
    add_param(ParamSpec::real("fps", 30.0).range(1e-3, 1000).describe("frame rate of the result"));
  }
  void compute(ComputeContext& ctx) const override {
    const Rig& rig = ctx.input_as<Rig>(port::rig);
    const Weights& w = ctx.input_as<Weights>(port::weights);
    const Eigen::MatrixXd W = weights_for_rig(w, rig, port::weights);
    Animation out;
    out.fps = ctx.param_as<double>("fps");
    out.frame_numbers = w.frame_numbers;
    for (Eigen::Index f = 0; f < W.rows(); ++f) {
      ctx.check_cancelled();
      out.frames.push_back(rig.evaluate(W.row(f).transpose()));
    }
    ctx.output(port::animation, std::move(out));
  }
};

class ErrorReport final : public graph::Node {
 public:
  ErrorReport() {
    add_input<ProportionMatch>(port::warp, "from TPS Match");
    add_input<Rig>(port::target, "the final target rig (augmented, or the base one)");
    add_input<Rig>(port::deformed, "its deformed twin");
    add_input<Weights>(port::base_weights, "weights before (on the base shapes)");
    add_input<Weights>(port::weights, "weights after (on the final rig)");
    add_input<ExpressionSpaces>(port::spaces, "problematic frames, for the report").optional = true;
    add_input<SupplementInfo>(port::supplement, "the shapes added, for the report").optional = true;
    add_input<Animation>(port::truth,
                         "ground-truth target frames: full-surface errors "
                         "(an empty animation counts as none)")
        .optional = true;
    add_input<ObjSequence>(port::truth_frames,
                           "or the ground truth read a frame at a time (Open Sequence), so that "
                           "it is never resident as a whole (no frames counts as none)")
        .optional = true;
    add_output<RetargetReport>(port::report,
                               "per-frame marker (and surface) errors, before and after");
  }
  void compute(ComputeContext& ctx) const override {
    const ProportionMatch& match = ctx.input_as<ProportionMatch>(port::warp);
    const Rig& target = ctx.input_as<Rig>(port::target);
    const Rig& deformed = ctx.input_as<Rig>(port::deformed);
    const Weights& base = ctx.input_as<Weights>(port::base_weights);
    const Weights& final_weights = ctx.input_as<Weights>(port::weights);
    RetargetReport report;
    if (ctx.has_input(port::supplement)) {
      const SupplementInfo& s = ctx.input_as<SupplementInfo>(port::supplement);
      report.options = s.options;
      report.result.added = s.added;
    } else {
      report.options.strategy = SupplementalStrategy::None;
    }
    report.options.tps.regularization = match.warp.regularization;
    // The held-out figures solve as the final weights were solved.
    report.options.smoothing_hz = final_weights.smoothing_hz;
    if (ctx.has_input(port::spaces)) {
      const ExpressionSpaces& spaces = ctx.input_as<ExpressionSpaces>(port::spaces);
      report.options.variance_kept = spaces.variance_kept;
      report.result.spaces = spaces.regions;
    }
    const std::optional<TruthFrames> truth = truth_input(ctx);
    const Eigen::MatrixXd W_base = weights_for_rig(base, deformed, port::base_weights);
    const Eigen::MatrixXd W_final = weights_for_rig(final_weights, deformed, port::weights);
    report.result.frames = frame_reports(
        match, report.result.spaces, target, W_base, marker_residuals(match, deformed, W_base),
        W_final, marker_residuals(match, deformed, W_final), truth ? &*truth : nullptr);
    attach_held_out_errors(report.result.frames, match, deformed, base.num_shapes(),
                           assign_shapes_to_regions(deformed, match.marker_vertices, match.regions,
                                                    report.options.shared_region_fraction),
                           weight_solve_options(report.options, match));
    report.result.base_weights = base;
    report.result.weights = final_weights;
    report.result.has_truth = truth.has_value();
    ctx.output(port::report, std::move(report));
  }

 private:
  // The truth wired to either input (frames of a FullMesh animation, or read one at a time).
  static std::optional<TruthFrames> truth_input(const ComputeContext& ctx) {
    const bool resident =
        ctx.has_input(port::truth) && ctx.input_as<Animation>(port::truth).num_frames() > 0;
    const bool streamed = ctx.has_input(port::truth_frames) &&
                          ctx.input_as<ObjSequence>(port::truth_frames).num_frames() > 0;
    if (resident && streamed)
      throw graph::PortError(port::truth_frames, "a truth is wired to 'truth' as well");
    if (resident) return resident_truth(ctx.input_as<Animation>(port::truth));
    if (!streamed) return std::nullopt;
    auto frames = ctx.shared_input<ObjSequence>(port::truth_frames);
    return TruthFrames{frames->num_frames(), [frames](int f) { return frames->read_frame(f); }};
  }
};

// A second head stabilisation of TPS Match's marker capture, aware of the target's expression, so
// that one match feeds both candidates of Choose Retarget.
class StabiliseHead final : public graph::Node {
 public:
  StabiliseHead() {
    add_input<ProportionMatch>(port::warp, "from TPS Match (stable_markers set)");
    add_input<Rig>(port::target, "the target rig (TPS Match.target)");
    add_output<ProportionMatch>(port::warp,
                                "the same match, the head fitted onto the target's expression "
                                "(as it came where there is nothing to refit)");
  }
  void compute(ComputeContext& ctx) const override {
    const ProportionMatch& rigid = ctx.input_as<ProportionMatch>(port::warp);
    if (!can_stabilise_with_expression(rigid))
      return ctx.set_output(port::warp, ctx.input(port::warp));
    ctx.output(port::warp, stabilise_match_with_expression(rigid, ctx.input_as<Rig>(port::target)));
  }
};

// Of two retargets of one shot, passes on the one whose markers held out of the solve are fitted
// better (choose_by_held_out_error): rig, weights and report as they came, the report naming the
// choice. Each candidate is the Error Report of a branch and the rig and weights that report saw.
class ChooseRetarget final : public graph::Node {
 public:
  ChooseRetarget() {
    declare_candidate("", "");
    declare_candidate(kAlternative, " of the alternative (unwired: the first is passed on)");
    add_output<RetargetReport>(port::report, "the kept retarget's report, naming the choice");
    add_output<Rig>(port::target, "the kept retarget's final target rig");
    add_output<Weights>(port::weights, "the kept retarget's final weights");
    add_output<Weights>(port::base_weights, "the kept retarget's base weights");
    for (ParamSpec& spec : option_params({RetargetStage::Choose})) add_param(std::move(spec));
    add_param(ParamSpec::text("name", "first").describe("the first retarget's name in the report"));
    add_param(ParamSpec::text("alternative_name", "alternative")
                  .describe("the alternative's name in the report"));
  }
  void compute(ComputeContext& ctx) const override {
    const RetargetReport& first = ctx.input_as<RetargetReport>(port::report);
    const std::string alternative_report = std::string(kAlternative) + port::report;
    if (!ctx.has_input(alternative_report) ||
        !read_options(ctx, {RetargetStage::Choose}).choose_stabilisation) {
      for (const char* port : {port::report, port::target, port::weights, port::base_weights})
        ctx.set_output(port, ctx.input(port));
      return;
    }
    const RetargetReport& alternative = ctx.input_as<RetargetReport>(alternative_report);
    CandidateChoice choice;
    try {
      choice = choose_by_held_out_error(first.result, ctx.param_as<std::string>("name"),
                                        alternative.result,
                                        ctx.param_as<std::string>("alternative_name"));
    } catch (const InputError& e) {
      throw graph::PortError(alternative_report, e.what());
    }
    const std::string prefix = choice.chosen == 1 ? kAlternative : "";
    RetargetReport kept = choice.chosen == 1 ? alternative : first;
    kept.result.choice = std::move(choice);
    ctx.output(port::report, std::move(kept));
    for (const char* port : {port::target, port::weights, port::base_weights})
      ctx.set_output(port, ctx.input(prefix + port));
  }

 private:
  static constexpr const char* kAlternative = "alternative_";
  void declare_candidate(const std::string& prefix, const std::string& of) {
    add_input<RetargetReport>(prefix + port::report, "Error Report" + of).optional = !of.empty();
    add_input<Rig>(prefix + port::target, "the final target rig that report saw" + of).optional =
        !of.empty();
    add_input<Weights>(prefix + port::weights, "its final weights" + of).optional = !of.empty();
    add_input<Weights>(prefix + port::base_weights, "its base weights" + of).optional = !of.empty();
  }
};

}  // namespace

void register_retarget_nodes(graph::Registry& registry) {
  registry.register_node<TpsMatch>(
      {kTpsMatch, "Retarget", 1,
       "Kim et al. §3.1: fits a 3D thin plate spline from the target neutral's markers onto the "
       "source neutral's and warps the target rig to the source's proportions."});
  registry.register_node<PcaCompare>(
      {kPcaCompare, "Retarget", 1,
       "Kim et al. §3.2: per region, PCA of the deformed target's marker deltas; source frames "
       "outside the target's range on a kept axis are problematic (Fig. 4)."});
  registry.register_node<NnlsSolve>(
      {kNnlsSolve, "Retarget", 2,
       "Per frame, blendshape weights in [0, 1] minimising the marker (or dense) error: a "
       "bounded least-squares active-set solve, frames in parallel."});
  registry.register_node<ShellSculpt>(
      {kShellSculpt, "Retarget", 2,
       "Kim et al. §3.3: residuals of chosen frames, mapped back by the inverse TPS and spread "
       "by a linear shell, become new named shapes on the target rig."});
  // Version 2: smoothing_hz's default became auto (-1); a preset saved before meant 0.
  for (const char* type : {kNnlsSolve, kShellSculpt})
    registry.register_upgrader(
        type, 1, [](graph::NodeUpgrade& u) { u.params.try_emplace("smoothing_hz", 0.0); });
  registry.register_node<ApplyWeights>(
      {kApplyWeights, "Retarget", 1, "Poses a rig with weights: one target frame per row."});
  registry.register_node<StabiliseHead>(
      {kStabiliseHead, "Retarget", 1,
       "Mocap with stable markers: removes the head motion again, fitting the stable markers onto "
       "where the target's expression puts them (an eye corner moves in a blink), re-solving in "
       "turn; TPS Match's expression_stabilisation does the same inside the match."});
  registry.register_node<ChooseRetarget>(
      {kChooseRetarget, "Retarget", 1,
       "Of two retargets of one shot (the mocap preset: rigid and expression-aware head "
       "stabilisation), keeps the one with the lower mean marker error at markers held out of the "
       "solve, the only evidence a capture without truth gives."});
  registry.register_node<ErrorReport>(
      {kErrorReport, "Retarget", 1,
       "Marker error before (base weights) and after (final weights) per frame, and the "
       "full-surface error against a ground truth when one is wired."});
}

}  // namespace fg::nodes
