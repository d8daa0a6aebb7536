// The whole method of Kim et al. 2011 on core types, as one plain function:
//   1. TPS fit of the target neutral's markers onto the source neutral's, warp of the target rig
//      (the deformed target);
//   2. per region, PCA comparison of the expression spaces → problematic frames;
//   3. base bounded least squares per frame (the paper's NNLS; each shape only acts on the
//      markers of the regions it belongs to: one block solve over all regions);
//   4. supplemental shapes: residuals of chosen (frame, region) pairs, at the markers or on the
//      whole region (dense), brought back by the inverse warp and spread by the linear shell into
//      new named shapes on the target rig (with their warped twins on the deformed rig);
//   5. all frames solved again on the augmented rig; per-frame errors before and after.
// Marker-only sources (mocap): the neutral markers come from a chosen frame or a separate capture,
// and rigid head motion is removed first by a Kabsch fit of chosen stable markers.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/error_stats.hpp"
#include "core/expression_space.hpp"
#include "core/linear_shell.hpp"
#include "core/option_table.hpp"
#include "core/retarget_case.hpp"
#include "core/tps.hpp"
#include "core/weights.hpp"

namespace fg {

// Where the residual a new shape is built from is measured.
enum class ResidualMode {
  Markers,  // at the region's markers only, given a field by RetargetOptions::marker_field
  Dense,    // every region vertex (full-mesh sources only), the shell only fades the border;
            // the final solve then fits the whole surface (RetargetOptions::dense_fit) without
            // letting a frame's marker error exceed the marker fit's (dense_marker_slack)
  Auto,     // dense where the source allows it (a full-mesh source with a neutral mesh, or the
            // target's vertex count), else markers (marker-only mocap): resolve_residual_mode
};

// How a residual known at the markers only becomes a field over the face.
enum class MarkerField {
  // The non-negative combination of the region's own target shapes that best matches the
  // residual at the markers (target_delta_field): between the markers the face moves the way the
  // rig's own expressions move it. Measured on held-out ICT identity pairs it is the only marker
  // field that does not make marker-only retargets worse (README, Accuracy).
  TargetDeltas,
  Shell,  // the paper: the residual brought back by the inverse TPS and spread by the linear shell
};

// Which (frame, region) pairs get a new shape.
enum class SupplementalStrategy {
  None,       // no sculpted shapes (the mirror images of mirror_shapes still come first)
  PerFrame,   // the paper: one shape per problematic frame and region
  Greedy,     // repeatedly the frame and region with the largest marker residual, re-solving
              // after each shape, until max_new_shapes or residual_threshold; with marker
              // residuals, a shape only where held-out markers say so (validate_shapes)
  Clustered,  // per region: problematic frames (and frames above residual_threshold) grouped by
              // residual direction into at most max_new_shapes clusters, one shape per cluster
  // Per_frame where the residual is known on the whole surface (dense residuals: within 1.10× the
  // oracle on held-out ICT pairs like greedy, but no frame of the procedural sample made worse,
  // where greedy's largest residuals include expressions the target has in its own style), none
  // where it is known at the markers only: on held-out ICT identity pairs no marker-residual method
  // measured (the paper's shell, the target-delta field, per_frame or greedy) avoided making some
  // faces worse than the base solve, so marker-only sources get only the mirror images
  // (RetargetOptions::mirror_shapes, which every strategy starts from) unless asked for more
  // (resolve_strategy; README, Accuracy).
  Auto,
};

// Parse / print the CLI spellings: "markers" | "dense"; "none" | "per_frame" | "greedy" |
// "clustered". Parsing throws InputError naming `parameter` on anything else.
ResidualMode parse_residual_mode(const std::string& text, const std::string& parameter);
SupplementalStrategy parse_strategy(const std::string& text, const std::string& parameter);
std::string to_string(ResidualMode mode);
std::string to_string(SupplementalStrategy strategy);

// RetargetOptions::smoothing_hz: the cutoff chosen per shot.
inline constexpr double kAutoSmoothing = -1;

struct RetargetOptions {
  TpsOptions tps;               // the proportion-matching warp (λ = 0: interpolating)
  double variance_kept = 0.95;  // PCA compare: fraction of target variance kept
  // A shape belongs to every region holding ≥ this fraction of its largest per-region marker
  // energy (assign_shapes_to_regions): 1 = one region each, 0 = every region it moves.
  double shared_region_fraction = 0.25;
  // Bounded solve: λ and μ relative to the mean diagonal of BᵀB (so they do not depend on units).
  // A small λ makes the rank-deficient region blocks well posed.
  double l2 = 1e-6;
  double temporal = 0.0;
  // Relations of the rig description (core/rig_description.hpp, core/shape_weights.hpp):
  // exclusive groups exact per frame, symmetry pairs pulled together by this strength.
  bool exclusive = false;
  double symmetry = 0.0;
  // Spacetime smoothing: the cutoff frequency (Hz) of a second-difference penalty on the weights
  // over the whole shot, solved as one bounded problem (0: frame by frame); lookahead ≥ 0 solves
  // it live with that many frames of latency (-1: offline). kAutoSmoothing: for a marker-only
  // source the cutoff that best predicts the markers of frames held out of the solve
  // (resolve_smoothing_cutoff, core/smoothing_cutoff.hpp; 0 where they show no clear gain), for a
  // full-mesh source 0.
  double smoothing_hz = kAutoSmoothing;
  bool robust_smoothing = false;  // Huber's penalty instead (offline; see core/shape_weights.hpp)
  int lookahead = -1;
  ResidualMode residuals = ResidualMode::Auto;
  MarkerField marker_field = MarkerField::TargetDeltas;
  SupplementalStrategy strategy = SupplementalStrategy::Auto;
  int max_new_shapes = 16;  // greedy: in all; clustered: per region; per_frame: ignored
  // Marker RMS (source units) under which a frame needs no shape: greedy stops there, clustered
  // adds frames above it to the problematic ones, per_frame skips problematic frames under it.
  double residual_threshold = 0.0;
  // ... and under which, relative to the source's own marker motion in that region and frame
  // (RMS of frame − neutral), it needs none either: a flagged frame whose residual is a few
  // percent of its motion is noise of the warp, and a shape made from it only overfits markers.
  double min_residual_fraction = 0.1;
  // ... and a problematic frame needs none when it leaves the target's range by at most this
  // fraction of the range's reach from the neutral on every axis that flagged it
  // (relative_excursion): it performs an expression the target has, a little more strongly, and a
  // shape made from it would replace the target's own version of that expression by the source's
  // on every frame that uses it. 0: every flagged frame (the paper). Per_frame and clustered.
  double min_excursion_fraction = 0.1;
  ShellOptions shell;
  // Dense mode: region vertices within this many rings of the region's border are left to the
  // shell (a smooth fade to the still part of the face) instead of taking the residual.
  int dense_border_rings = 2;
  // Dense mode: the solves after the base one fit every target vertex (against the source's
  // expression delta at its corresponding point) instead of the markers only, so a new shape is
  // used where it matches the whole surface, not merely where it helps the markers.
  bool dense_fit = true;
  // Dense fit: per frame, the marker RMS may exceed that of the marker fit on the same rig by at
  // most this fraction. Where the dense weights would, the frame takes the point nearest them on
  // the segment from the marker-fit weights (limit_marker_error): the surface fit then gives way
  // only as far as the markers — the one thing measured on the target — require. ≤ 1e9 (in
  // effect no limit).
  double dense_marker_slack = 0.0;
  // Dense fit: a per-vertex weight file of the target (core/io/vertex_mask.hpp; one weight ≥ 0
  // per vertex): each vertex's residual counts that much, 0 leaving it out, so the fit can be
  // restricted to (or lean on) regions. Read by the nodes (NNLS Solve, Shell Sculpt's greedy
  // re-solves), not by retarget(), which refuses it. Empty: every vertex 1.
  OptionFile dense_mask;
  std::string shape_prefix = "supp";  // new shapes are named <prefix>_<region>_f<frame number>
  // Before any other new shape: the mirror image of each of the rig's shapes whose counterpart
  // the rig lacks (core/mesh_symmetry.hpp), named by the side convention (eyeBlink_L →
  // eyeBlink_R), kept only where leave-markers-out validation says it lowers the error.
  bool mirror_shapes = true;
  // Greedy with marker residuals: a shape is added only where leave-markers-out validation of
  // the way it is built (core/marker_validation.hpp) says the error at held-out markers falls,
  // and greedy stops when no region's worst frame lowers it. Off: greedy adds max_new_shapes.
  bool validate_shapes = true;
  int validation_folds = 5;  // validated greedy: spatial blocks of each region's markers (≥ 2)

  // Marker-only sources.
  int neutral_frame = 0;                     // frame index taken as the neutral capture ...
  std::optional<Positions> neutral_markers;  // ... unless a separate capture is given (#M×3)
  std::vector<std::string>
      stable_markers;  // names for the rigid fit; empty: no head motion removal
  // With stable markers: they are fitted onto where the target's expression puts them (an eye
  // corner moves in a blink), re-solving in turn (core/head_stabilisation.hpp). Off by default:
  // it needs a rig that can make the capture's expressions. With every shape (the ICT capture of
  // bench_spacetime) it cuts the smoothed solve's full-face error by 30%; on the tuning ICT pairs,
  // whose targets lack 20 shapes, it ranged from 3% better to 6% worse (worse where jawOpen is
  // missing: the stand-in expression moves the stable markers wrongly).
  bool expression_stabilisation = false;
  // Marker-only sources with stable markers and expression_stabilisation off: retarget the shot
  // both ways (rigid and expression-aware head stabilisation) and keep the one with the lower mean
  // error at markers held out of the solve (choose_by_held_out_error). Which is better depends on
  // the target: on held-out ICT pairs this evidence picked the one nearer the truth on 9 of 10,
  // and the one wrong pick cost 1.2% (README, Accuracy). Costs a second retarget.
  bool choose_stabilisation = true;
};

struct AddedShape {
  std::string name;
  std::string region;
  int frame = -1;  // frame index the shape was made from (-1: a mirror image)
  int frame_number = 0;
  double residual_rms = 0;  // marker RMS of that frame in that region when the shape was made
  // A mirror image (RetargetOptions::mirror_shapes): the rig's shape it mirrors; frame -1,
  // residual_rms 0, region the first it acts in.
  std::string mirror_of;
};

struct FrameReport {
  int frame_number = 0;
  ErrorStats marker_base, marker_final;  // at all markers, deformed-target space (source units)
                                         // base: marker solve on the original rig
  std::optional<ErrorStats> surface_base, surface_final;  // all target vertices vs truth
  std::vector<std::string> problematic_regions;           // regions that flagged this frame
  // The quality estimate without ground truth: marker RMS at markers held out of the solve
  // (held_out_marker_errors), on the base rig and on the final one, and the final one per region
  // (region name, RMS) in the markers' region order.
  double held_out_base = 0, held_out_final = 0;
  std::vector<std::pair<std::string, double>> held_out_final_regions;
};

// Two retargets of one shot judged by held-out markers (choose_by_held_out_error).
struct CandidateChoice {
  std::vector<std::pair<std::string, double>> held_out;  // per candidate: name, mean held-out RMS
  int chosen = 0;                                        // index into held_out
  const std::string& chosen_name() const { return held_out[static_cast<size_t>(chosen)].first; }
};

struct RetargetResult {
  TpsWarp warp;     // target neutral → source neutral
  Rig target;       // the target rig with the supplemental shapes appended
  Rig deformed;     // its warped twin (same shape order)
  Regions regions;  // per-vertex regions of the target used for sculpting
  std::vector<std::vector<int>> shape_regions;  // #K (augmented) region indices per shape
  std::vector<RegionExpressionSpace> spaces;    // per region, from the base rig
  Weights base_weights;                         // #F×#K_base on the original target
  Weights weights;                              // #F×#K_augmented
  std::vector<AddedShape> added;
  std::vector<FrameReport> frames;  // #F
  bool has_truth = false;
  std::vector<std::pair<std::string, double>> timings_ms;  // stage name → wall milliseconds
  // When two retargets of the shot were made and this one kept (choose_stabilisation).
  std::optional<CandidateChoice> choice;

  // The retargeted target frame f (#V×3) with the final (or base) weights.
  Positions target_frame(int f, bool final_weights = true) const;
};

// The paper's exact method (Kim et al. 2011), one switch away from the defaults: marker residuals
// spread by the shell, one shape per problematic frame and region, every flagged frame taken.
RetargetOptions paper_options();

// ResidualMode::Auto made concrete for a source: Dense for a full-mesh source that has a neutral
// mesh or the target's vertex count (a surface correspondence can be made), else Markers. Other
// modes are returned as they are.
ResidualMode resolve_residual_mode(ResidualMode mode, Animation::Kind source_kind,
                                   bool has_source_neutral, int source_vertices,
                                   int target_vertices);

// SupplementalStrategy::Auto made concrete for the (resolved) residual mode: PerFrame for Dense,
// None for Markers. Other strategies are returned as they are.
SupplementalStrategy resolve_strategy(SupplementalStrategy strategy, ResidualMode residuals);

// Whether retarget() makes two retargets of a source of `kind` with `options` and keeps one
// (RetargetOptions::choose_stabilisation): a marker-only source with stable markers, choosing on,
// and expression stabilisation not asked for outright.
bool chooses_stabilisation(const RetargetOptions& options, Animation::Kind kind);

// Of two retargets of one shot, the one with the lower mean RMS at the markers held out of the
// solve (FrameReport::held_out_final), the only evidence a capture without truth gives; a tie
// keeps `first`. Each candidate is named in the choice. Throws InputError when the two do not
// cover the same frames.
CandidateChoice choose_by_held_out_error(const RetargetResult& first, std::string first_name,
                                         const RetargetResult& alternative,
                                         std::string alternative_name);

// Runs the method on `c`. Throws InputError naming the option or case part on bad input (e.g.
// dense residuals without a full-mesh source, stable markers that do not exist), SolveError on a
// numerical failure.
RetargetResult retarget(const RetargetCase& c, const RetargetOptions& options = {});

// Mean and worst over frames of a per-frame figure, for summaries.
struct ErrorSummary {
  double mean = 0;
  double worst = 0;
  int worst_frame_number = 0;
};
enum class ErrorKind {
  MarkerBase,
  MarkerFinal,
  SurfaceBase,
  SurfaceFinal,
  HeldOutBase,  // FrameReport::held_out_base
  HeldOutFinal,
};
// Over `frames` (indices; all when empty) of the per-frame RMS. Surface kinds need truth.
ErrorSummary summarize(const RetargetResult& result, ErrorKind kind,
                       const std::vector<int>& frames = {});

}  // namespace fg
