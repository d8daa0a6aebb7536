#include "core/retarget_options.hpp"

#include <string>
#include <vector>

#include "core/error.hpp"

namespace fg {
namespace {

constexpr std::string_view kResidualModes[] = {"markers", "dense", "auto"};
constexpr std::string_view kMarkerFields[] = {"target_deltas", "shell"};
constexpr std::string_view kStrategies[] = {"none", "per_frame", "greedy", "clustered", "auto"};

using O = RetargetOptions;
using enum RetargetStage;

// The nodes declare their parameters in this order.
std::vector<RetargetOption> make_table() {
  // clang-format off
  return {
    option<&O::tps, &TpsOptions::regularization>("tps_lambda", Match, {0, 1e6},
      "TPS smoothing λ in normalised units (0 interpolates the markers exactly)"),
    option<&O::neutral_frame>("neutral_frame", Match, {0, 1e9},
      "frame index taken as the source neutral when no source_neutral is wired"),
    option<&O::stable_markers>("stable_markers", Match, {},
      "mocap: comma-separated marker names for removing rigid head motion (empty: none)"),
    option<&O::expression_stabilisation>("expression_stabilisation", Match, {},
      "mocap with stable_markers: fit them onto where the target's expression puts them (an eye "
      "corner moves in a blink), not onto the neutral, re-solving in turn"),

    option<&O::variance_kept>("variance_kept", Compare, {1e-6, 1},
      "fraction of the deformed target's variance the kept PCA axes explain"),

    option<&O::l2>("l2", Solve, {0, 1e6},
      "pull of the weights towards 0, relative to the mean diagonal of BᵀB"),
    option<&O::temporal>("temporal", Solve, {0, 1e6},
      "pull towards the previous frame's weights, relative to the mean diagonal of BᵀB"),
    option<&O::exclusive>("exclusive", Solve, {},
      "at most one weight of each exclusive group of the rig description above 0, exact per frame "
      "(branch and bound)"),
    option<&O::symmetry>("symmetry", Solve, {0, 1e6},
      "pull of each symmetry pair of the rig description together, relative to the mean diagonal "
      "of BᵀB"),
    option<&O::smoothing_hz>("smoothing_hz", Solve, {kAutoSmoothing, 1000},
      "spacetime smoothing: cutoff frequency (Hz) of a second-difference penalty over the whole "
      "shot, solved as one bounded problem (0: frame by frame); -1 (auto): for a marker-only "
      "source the cutoff that best predicts the markers of frames held out of the solve (0, or "
      "16 down to 2 Hz below a quarter of the frame rate; the least smoothing within one "
      "standard error of the best), for a full-mesh source 0"),
    option<&O::robust_smoothing>("robust_smoothing", Solve, {},
      "spacetime smoothing offline: Huber's penalty on the second differences, scaled by the "
      "marker noise, so events the noise cannot explain (a blink's onset) are not flattened"),
    option<&O::lookahead>("lookahead", Solve, {-1, 1000000},
      "spacetime smoothing live: frames of lookahead, the latency (-1: the whole shot, offline)"),
    option<&O::shared_region_fraction>("shared_region_fraction", Solve, {0, 1},
      "a shape acts in every region holding at least this share of its peak marker energy"),
    option<&O::dense_mask>("dense_mask", Solve, {},
      "dense fit: a per-vertex weight file of the target (one weight >= 0 per vertex per line, "
      "'#' comments): each vertex counts that much, 0 leaves it out (empty: every vertex 1); a "
      "marker fit has none (an error with NNLS Solve's fit = markers)"),

    option<&O::strategy>("strategy", Sculpt, {},
      "auto: per_frame for dense residuals, none for marker residuals; none: no sculpted shapes "
      "(mirror images still, see mirror_shapes); per_frame: one shape per "
      "problematic frame and region (the paper); greedy: the worst (frame, region) repeatedly, "
      "re-solving (with marker residuals, see validate_shapes); clustered: problematic residuals grouped by direction"),
    option<&O::residuals>("residuals", Sculpt, {},
      "auto: dense for full-mesh sources, markers for marker-only ones; markers: residual at the "
      "region's markers (the paper); dense: at every region vertex (full-mesh sources)"),
    option<&O::marker_field>("marker_field", Sculpt, {},
      "marker residuals: target_deltas: the field of the best non-negative mix of the region's "
      "own shapes; shell: spread by the linear shell (the paper)"),
    option<&O::mirror_shapes>("mirror_shapes", Sculpt, {},
      "first, the mirror image of each rig shape whose counterpart the rig lacks (eyeBlink_L → "
      "eyeBlink_R), kept where leave-markers-out validation says it lowers the error"),
    option<&O::validate_shapes>("validate_shapes", Sculpt, {},
      "greedy with marker residuals: add a shape only where leave-markers-out validation of how "
      "it is built lowers the error at held-out markers, and stop when none does"),
    option<&O::validation_folds>("validation_folds", Sculpt, {2, 1000},
      "validated greedy: folds of the leave-markers-out split (spatial blocks of each region's "
      "markers); more folds hold out fewer markers at a time"),
    option<&O::max_new_shapes>("max_new_shapes", Sculpt, {0, 10000},
      "greedy: shapes in all; clustered: per region; per_frame: ignored"),
    option<&O::residual_threshold>("residual_threshold", Sculpt, {0, 1e9},
      "marker RMS (source units) under which a frame needs no shape"),
    option<&O::min_residual_fraction>("min_residual_fraction", Sculpt, {0, 1e3},
      "... or under this fraction of the source's own marker motion in that region"),
    option<&O::min_excursion_fraction>("min_excursion_fraction", Sculpt, {0, 1e3},
      "per_frame / clustered: no shape from a flagged frame beyond the target's range by at most "
      "this fraction of the range's reach (0: every flagged frame, the paper)"),
    option<&O::dense_marker_slack>("dense_marker_slack", Sculpt, {0, 1e9},
      "dense fit: a frame's marker RMS may exceed the marker fit's by at most this fraction"),
    option<&O::shell, &ShellOptions::ks>("shell_ks", Sculpt, {0, 1e6},
      "linear shell stretch stiffness"),
    option<&O::shell, &ShellOptions::kb>("shell_kb", Sculpt, {0, 1e6},
      "linear shell bend stiffness"),
    option<&O::dense_border_rings>("dense_border_rings", Sculpt, {0, 1000},
      "dense: rings at a region's border left to the shell's fade"),
    option<&O::dense_fit>("dense_fit", Sculpt, {},
      "dense: greedy's re-solves fit the whole surface (match NNLS Solve fit = dense)"),
    option<&O::shape_prefix>("shape_prefix", Sculpt, {},
      "new shapes are named PREFIX_REGION_fNNNN"),

    option<&O::choose_stabilisation>("choose_stabilisation", Choose, {},
      "keep the retarget with the lower mean held-out marker error: for mocap with "
      "stable_markers, of rigid and expression-aware head stabilisation (off: rigid, or "
      "expression_stabilisation's; Choose Retarget: off keeps the first)"),
  };
  // clang-format on
}

}  // namespace

std::span<const std::string_view> option_spellings(ResidualMode) {
  return kResidualModes;
}
std::span<const std::string_view> option_spellings(MarkerField) {
  return kMarkerFields;
}
std::span<const std::string_view> option_spellings(SupplementalStrategy) {
  return kStrategies;
}

std::span<const RetargetOption> retarget_option_table() {
  static const std::vector<RetargetOption> table = make_table();
  return table;
}

void validate_retarget_options(const RetargetOptions& options) {
  validate_options(retarget_option_table(), options);
  check_smoothing_hz(options.smoothing_hz);
}

void check_smoothing_hz(double hz) {
  if (hz < 0 && hz != kAutoSmoothing)
    throw InputError("smoothing_hz must be -1 (auto) or >= 0, not " + std::to_string(hz));
}

}  // namespace fg
