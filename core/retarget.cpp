#include "core/retarget.hpp"

#include <tbb/parallel_invoke.h>

#include <chrono>

#include "core/error.hpp"
#include "core/region_assignment.hpp"
#include "core/retarget_options.hpp"
#include "core/retarget_stages.hpp"

namespace fg {
namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  explicit StageTimer(std::vector<std::pair<std::string, double>>& out) : out_(out) {}
  void lap(const std::string& stage) {
    const auto now = Clock::now();
    out_.emplace_back(stage, std::chrono::duration<double, std::milli>(now - start_).count());
    start_ = now;
  }

 private:
  std::vector<std::pair<std::string, double>>& out_;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

ResidualMode parse_residual_mode(const std::string& text, const std::string& parameter) {
  return static_cast<ResidualMode>(
      parse_spelling(option_spellings(ResidualMode{}), text, parameter, "residual mode"));
}

SupplementalStrategy parse_strategy(const std::string& text, const std::string& parameter) {
  return static_cast<SupplementalStrategy>(
      parse_spelling(option_spellings(SupplementalStrategy{}), text, parameter, "strategy"));
}

std::string to_string(ResidualMode mode) {
  return std::string(option_spellings(mode)[static_cast<size_t>(mode)]);
}

std::string to_string(SupplementalStrategy strategy) {
  return std::string(option_spellings(strategy)[static_cast<size_t>(strategy)]);
}

Positions RetargetResult::target_frame(int f, bool final_weights) const {
  if (final_weights) return target.evaluate(weights.W.row(f).transpose());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(target.num_shapes());
  w.head(base_weights.num_shapes()) = base_weights.W.row(f).transpose();
  return target.evaluate(w);
}

RetargetOptions paper_options() {
  RetargetOptions o;
  o.residuals = ResidualMode::Markers;
  o.marker_field = MarkerField::Shell;
  o.strategy = SupplementalStrategy::PerFrame;
  o.min_residual_fraction = 0;
  o.min_excursion_fraction = 0;
  o.mirror_shapes = false;
  o.validate_shapes = false;
  o.choose_stabilisation = false;
  return o;
}

ResidualMode resolve_residual_mode(ResidualMode mode, Animation::Kind source_kind,
                                   bool has_source_neutral, int source_vertices,
                                   int target_vertices) {
  if (mode != ResidualMode::Auto) return mode;
  const bool correspondable = has_source_neutral || source_vertices == target_vertices;
  return source_kind == Animation::Kind::FullMesh && correspondable ? ResidualMode::Dense
                                                                    : ResidualMode::Markers;
}

SupplementalStrategy resolve_strategy(SupplementalStrategy strategy, ResidualMode residuals) {
  if (strategy != SupplementalStrategy::Auto) return strategy;
  return residuals == ResidualMode::Dense ? SupplementalStrategy::PerFrame
                                          : SupplementalStrategy::None;
}

namespace {

// The method once, with the head stabilisation `options` ask for.
RetargetResult retarget_once(const RetargetCase& c, const RetargetOptions& options) {
  RetargetOptions o = options;
  o.residuals = resolve_residual_mode(o.residuals, c.source.kind, c.source_neutral.has_value(),
                                      c.source.points_per_frame(), c.target.num_vertices());
  o.strategy = resolve_strategy(o.strategy, o.residuals);
  validate_retarget_options(o);
  if (!o.dense_mask.path.empty())  // core reads no files
    throw InputError("dense_mask '" + o.dense_mask.path +
                     "': retarget() reads no files; the graph (NNLS Solve, Shell Sculpt: facegraph "
                     "retarget, the editor, Python) reads the mask");
  if (o.residuals == ResidualMode::Dense && c.source.kind != Animation::Kind::FullMesh)
    throw InputError(
        "residuals=dense needs a full-mesh source animation (this one has markers only)");

  // The stages of core/retarget_stages.hpp, in order (the node graph runs the same ones).
  RetargetResult res;
  StageTimer timer(res.timings_ms);
  // The case outlives the match: alias it without owning.
  const std::shared_ptr<const Animation> source(std::shared_ptr<const void>(), &c.source);
  const ProportionMatch m = match_proportions(c.target, c.markers, source, c.source_neutral,
                                              source_marker_options(o), o.tps);
  res.warp = m.warp;
  res.regions = m.vertex_regions;
  res.target = with_match_regions(c.target, m);
  res.deformed = deform_rig(m, res.target);
  timer.lap("tps_match");

  res.spaces = compare_region_spaces(m, res.deformed, o.variance_kept);
  timer.lap("pca_compare");

  res.shape_regions = assign_shapes_to_regions(res.deformed, m.marker_vertices, m.regions,
                                               o.shared_region_fraction);
  // Auto smoothing: chosen once on the base rig, and every later solve smooths alike (as the
  // graph's base NNLS Solve passes its cutoff on with its weights).
  o.smoothing_hz = resolve_smoothing_cutoff(m, res.deformed, res.shape_regions, o).hz;
  timer.lap("smoothing_cutoff");
  const Eigen::MatrixXd W_base =
      solve_marker_weights(m, res.deformed, res.shape_regions, weight_solve_options(o, m));
  const Eigen::MatrixXd R_base = marker_residuals(m, res.deformed, W_base);
  res.base_weights = make_weights(c.target, c.source.frame_numbers, W_base);
  res.base_weights.smoothing_hz = o.smoothing_hz;
  timer.lap("base_solve");

  const bool dense_fit = o.residuals == ResidualMode::Dense && o.dense_fit;
  std::optional<DenseSource> dense;
  if (o.residuals == ResidualMode::Dense) dense = dense_source(m, res.target, res.deformed);
  Supplement s = add_supplemental_shapes(m, res.target, res.deformed, res.shape_regions, res.spaces,
                                         W_base, o, dense ? &*dense : nullptr);
  res.target = std::move(s.target);
  res.deformed = std::move(s.deformed);
  res.shape_regions = std::move(s.shape_regions);
  res.added = std::move(s.added);
  timer.lap("supplemental");

  // Solved again even after greedy, whose re-solves use the dense normal equations: the final
  // weights are NNLS Solve's, bit for bit, in the graph and here.
  Eigen::MatrixXd W = W_base;
  if (!res.added.empty() || dense_fit) {
    W = dense_fit
            ? solve_dense_weights(*dense, m, res.deformed, res.shape_regions,
                                  weight_solve_options(o, m), o.dense_marker_slack)
            : solve_marker_weights(m, res.deformed, res.shape_regions, weight_solve_options(o, m));
  }
  const Eigen::MatrixXd R_final =
      (res.added.empty() && !dense_fit) ? R_base : marker_residuals(m, res.deformed, W);
  res.weights = make_weights(res.target, c.source.frame_numbers, W);
  res.weights.smoothing_hz = o.smoothing_hz;
  timer.lap("final_solve");

  res.has_truth = c.truth.has_value();
  const std::optional<TruthFrames> truth =
      c.truth ? std::optional<TruthFrames>(resident_truth(*c.truth)) : std::nullopt;
  res.frames = frame_reports(m, res.spaces, res.target, W_base, R_base, W, R_final,
                             truth ? &*truth : nullptr);
  attach_held_out_errors(res.frames, m, res.deformed, res.base_weights.num_shapes(),
                         res.shape_regions, weight_solve_options(o, m));
  timer.lap("report");
  return res;
}

}  // namespace

bool chooses_stabilisation(const RetargetOptions& options, Animation::Kind kind) {
  return options.choose_stabilisation && !options.expression_stabilisation &&
         !options.stable_markers.empty() && kind == Animation::Kind::MarkersOnly;
}

CandidateChoice choose_by_held_out_error(const RetargetResult& first, std::string first_name,
                                         const RetargetResult& alternative,
                                         std::string alternative_name) {
  if (first.frames.size() != alternative.frames.size())
    throw InputError("choosing between retargets: '" + first_name + "' has " +
                     std::to_string(first.frames.size()) + " frames, '" + alternative_name + "' " +
                     std::to_string(alternative.frames.size()));
  CandidateChoice choice;
  choice.held_out = {
      {std::move(first_name), summarize(first, ErrorKind::HeldOutFinal).mean},
      {std::move(alternative_name), summarize(alternative, ErrorKind::HeldOutFinal).mean}};
  choice.chosen = choice.held_out[1].second < choice.held_out[0].second ? 1 : 0;
  return choice;
}

RetargetResult retarget(const RetargetCase& c, const RetargetOptions& options) {
  if (!chooses_stabilisation(options, c.source.kind)) return retarget_once(c, options);
  RetargetOptions expression = options;
  expression.expression_stabilisation = true;
  // The two candidates side by side: each has serial stretches (the fits, the validations) that
  // the other's parallel loops fill.
  RetargetResult rigid, aware;
  tbb::parallel_invoke([&] { rigid = retarget_once(c, options); },
                       [&] { aware = retarget_once(c, expression); });
  const CandidateChoice choice = choose_by_held_out_error(rigid, "rigid", aware, "expression");
  RetargetResult& kept = choice.chosen == 0 ? rigid : aware;
  // Both runs' stages, each under its candidate's name: the choice cost them both.
  std::vector<std::pair<std::string, double>> timings;
  for (const auto* run : {&rigid, &aware})
    for (const auto& [stage, ms] : run->timings_ms)
      timings.emplace_back((run == &rigid ? "rigid " : "expression ") + stage, ms);
  kept.timings_ms = std::move(timings);
  kept.choice = choice;
  return std::move(kept);
}

ErrorSummary summarize(const RetargetResult& result, ErrorKind kind,
                       const std::vector<int>& frames) {
  ErrorSummary s;
  const int n =
      frames.empty() ? static_cast<int>(result.frames.size()) : static_cast<int>(frames.size());
  if (n == 0) return s;
  double sum = 0;
  s.worst = -1;
  for (int i = 0; i < n; ++i) {
    const FrameReport& fr =
        result.frames[static_cast<size_t>(frames.empty() ? i : frames[static_cast<size_t>(i)])];
    double e = 0;
    switch (kind) {
      case ErrorKind::MarkerBase:
        e = fr.marker_base.rms;
        break;
      case ErrorKind::MarkerFinal:
        e = fr.marker_final.rms;
        break;
      case ErrorKind::SurfaceBase:
        if (!fr.surface_base) throw InputError("summarize: the case has no truth frames");
        e = fr.surface_base->rms;
        break;
      case ErrorKind::HeldOutBase:
        e = fr.held_out_base;
        break;
      case ErrorKind::HeldOutFinal:
        e = fr.held_out_final;
        break;
      case ErrorKind::SurfaceFinal:
        if (!fr.surface_final) throw InputError("summarize: the case has no truth frames");
        e = fr.surface_final->rms;
        break;
    }
    sum += e;
    if (e > s.worst) {
      s.worst = e;
      s.worst_frame_number = fr.frame_number;
    }
  }
  s.mean = sum / n;
  return s;
}

}  // namespace fg
