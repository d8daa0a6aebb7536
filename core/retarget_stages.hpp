// The retarget pipeline (core/retarget.hpp) cut into its stages, so that the node graph (nodes/)
// runs exactly the code retarget() runs, one node per stage:
//   match_proportions        TPS Match     markers on both sides, the warp, vertex regions
//   compare_region_spaces    PCA Compare   per region expression spaces, problematic frames
//   solve_marker_weights /   NNLS Solve    bounded solve of every frame (markers, or dense fit)
//   solve_dense_weights
//   add_supplemental_shapes  Shell Sculpt  new shapes per strategy, on both rigs
//   frame_reports            Error Report  per-frame errors before / after
// Marker rows: a marker matrix has 3 rows per marker, xyz interleaved (row 3m + a).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/animation.hpp"
#include "core/region_assignment.hpp"
#include "core/retarget.hpp"
#include "core/shape_weights.hpp"
#include "core/smoothing_cutoff.hpp"
#include "core/surface_correspondence.hpp"

namespace fg {

// How the neutral and the motion of the source are taken at the markers.
struct SourceMarkerOptions {
  int neutral_frame = 0;  // frame index taken as the neutral when there is no neutral mesh
  std::optional<Positions> neutral_markers;  // mocap: a separate neutral capture (#M×3)
  std::vector<std::string> stable_markers;   // mocap: names for the rigid head-motion fit
  // mocap with stable markers: fit them onto where the target's expression puts them, not onto
  // the neutral (core/head_stabilisation.hpp; match_proportions; RetargetOptions).
  bool expression_stabilisation = false;
};

SourceMarkerOptions source_marker_options(const RetargetOptions& options);

// A separate neutral capture of a marker-only source, rows in `markers` order (#M×3): a single
// frame as it is; a take of several frames rigidly aligned (over the markers with data) and
// averaged marker by marker, leaving out the gaps longer than max_gap. `source` names the capture
// in messages; throws InputError naming a missing marker, or one without data in any frame.
Positions neutral_capture_markers(const Animation& capture, const MarkerSet& markers,
                                  const std::string& source);

// The source side at the markers, in MarkerSet order.
struct SourceMarkers {
  std::vector<Positions> frames;  // #F, each #M×3
  Positions neutral;              // #M×3
  Positions neutral_mesh;         // full-mesh sources: #Vs×3 neutral positions (else empty)
  // Marker captures with gaps longer than the reader's max_gap: #F, per frame the markers
  // (indices into the marker set, increasing) without data there, which every solve leaves out
  // of that frame. Empty when every marker has data in every frame.
  std::vector<std::vector<int>> dropped;
  // Marker captures with stable markers: their indices; with expression_stabilisation too, the
  // frames as captured (#F, head motion in). `frames` has the head motion removed.
  std::vector<Positions> captured;
  std::vector<int> stable;
};

// Throws InputError naming the marker (source vertex out of range, unknown source marker) or the
// option (neutral_frame out of range, unknown stable marker).
SourceMarkers source_markers(const Animation& source, const Mesh* source_neutral,
                             const MarkerSet& markers, const SourceMarkerOptions& options);

// What every stage after the TPS match shares (the "Warp" wire of the node graph).
struct ProportionMatch {
  MarkerSet markers;
  MarkerRegions regions;             // markers per region
  std::vector<int> marker_vertices;  // #M target vertex of each marker
  Regions vertex_regions;            // #V_target region of each target vertex (named as regions)
  std::shared_ptr<const Animation> source;  // the source animation (dense residuals read it)
  std::optional<Mesh> source_neutral;       // as given (dense correspondence)
  SourceMarkers source_points;
  Eigen::MatrixXd D;      // #3M×#F marker deltas of the source frames
  TpsWarp warp, swapped;  // target neutral → source neutral, and the swapped fit

  int num_frames() const { return static_cast<int>(D.cols()); }
  const std::vector<int>& frame_numbers() const { return source->frame_numbers; }
};

// Stage 1. Validates the inputs, takes the source at the markers, fits the TPS from the target
// neutral's markers onto the source neutral's and labels the target's vertices by region
// (target.regions when present, else nearest marker). A marker capture with stable markers has
// its head motion removed with the target's expression taken into account
// (stabilise_with_expression, with the warped target's marker deltas and a per-frame solve) when
// source_options.expression_stabilisation is on. `source` must outlive the result's use;
// pass an owning pointer, or an aliasing one to data that outlives it.
ProportionMatch match_proportions(const Rig& target, const MarkerSet& markers,
                                  std::shared_ptr<const Animation> source,
                                  std::optional<Mesh> source_neutral,
                                  const SourceMarkerOptions& source_options,
                                  const TpsOptions& tps_options);

// Whether `match` is of a marker capture with stable markers whose head motion was removed
// rigidly (so that stabilise_match_with_expression changes it).
bool can_stabilise_with_expression(const ProportionMatch& match);

// `rigid` (a match_proportions result) as match_proportions makes it with expression_stabilisation
// on, bit for bit, from the same `target`; `rigid` itself where can_stabilise_with_expression is
// false. The Stabilise Head node, so that one TPS Match can feed both candidates of a choice.
ProportionMatch stabilise_match_with_expression(const ProportionMatch& rigid, const Rig& target);

// ResidualMode::Auto made concrete for the match's source (core/retarget.hpp).
ResidualMode resolve_residual_mode(const ProportionMatch& match, const Rig& target,
                                   ResidualMode mode);

// `rig` with the match's vertex regions, and its warped twin (the deformed target).
Rig with_match_regions(Rig rig, const ProportionMatch& match);
Rig deform_rig(const ProportionMatch& match, const Rig& target_with_regions);

// Stage 2: per region, the deformed target's expression space against the source frames.
std::vector<RegionExpressionSpace> compare_region_spaces(const ProportionMatch& match,
                                                         const Rig& deformed, double variance_kept);

// Stage 3 (and 5): bounded solves of every frame, W #F×#K (solve_shape_weights,
// core/shape_weights.hpp: within the limits of the deformed rig's description; shapes whose
// column is zero keep their rest weight, 0).
// The weight solve's options for the source of `match` (its frame rate sets smoothing_hz's scale).
// smoothing_hz's auto is 0 for a full-mesh source; for a marker-only one it must have been
// resolved (resolve_smoothing_cutoff), else InputError.
WeightSolveOptions weight_solve_options(const RetargetOptions& options,
                                        const ProportionMatch& match);

// RetargetOptions::smoothing_hz made concrete for the solves on `deformed` (the base rig;
// shape_regions #K lists): a cutoff given as it is; kAutoSmoothing for a marker-only source the
// one choose_smoothing_cutoff (core/smoothing_cutoff.hpp) takes from frames held out of the
// marker solve, for a full-mesh source 0. Throws InputError on a value that is neither.
SmoothingCutoffChoice resolve_smoothing_cutoff(const ProportionMatch& match, const Rig& deformed,
                                               const std::vector<std::vector<int>>& shape_regions,
                                               const RetargetOptions& options);

// At the markers, each shape acting on the markers of its regions (shape_regions, #K lists).
Eigen::MatrixXd solve_marker_weights(const ProportionMatch& match, const Rig& deformed,
                                     const std::vector<std::vector<int>>& shape_regions,
                                     const WeightSolveOptions& options);

// Dense fit: every target vertex against the source's expression delta at its corresponding point.
// The deltas D (#3Vt×#F, rows 3v + a) are never stored: a solve needs only their products with a
// basis, and those are taken from the source frames a block of frames at a time. Stored, they
// were as large as the source frames themselves (24 bytes per vertex and frame), and writing
// them into fresh memory cost more than computing them.
struct DenseSource {
  SurfaceCorrespondence correspondence;     // target vertex → point on the source
  std::shared_ptr<const Animation> source;  // FullMesh frames (#Vs×3); null: an empty source
  Positions neutral;                        // #Vs×3 the source rest pose the deltas start from

  bool empty() const { return source == nullptr; }
  Eigen::Index rows() const { return 3 * static_cast<Eigen::Index>(correspondence.size()); }
  int num_frames() const { return source ? source->num_frames() : 0; }
  // Column f of D as #Vt×3: frame f − neutral at the corresponding points.
  Positions delta(int f) const;
  // BᵀD (#K×#F) for a basis B (#3Vt×#K); frames in parallel, the same on any thread count.
  Eigen::MatrixXd project(const Eigen::MatrixXd& B) const;
  // All of D (#3Vt×#F), for what needs its rows and not only BᵀD.
  Eigen::MatrixXd deltas() const;
  // #Vt per-vertex weights of the fit (RetargetOptions::dense_mask, read_vertex_mask): it
  // minimises Σ_v m_v‖B_v w − D_v‖², the problem with rows scaled by √m_v. Empty: every vertex 1.
  // Only the fit reads them (solve_dense_weights, greedy's dense re-solves), not the residuals.
  Eigen::VectorXd vertex_weights;
};
// Throws InputError when the source is marker-only, or has no neutral mesh and a vertex count
// different from the target's.
DenseSource dense_source(const ProportionMatch& match, const Rig& target, const Rig& deformed);
// From the normal equations (BᵀB and BᵀD: the same minimisers as the rows, to rounding), except
// with robust smoothing, whose noise estimate needs the rows' residual.
Eigen::MatrixXd solve_dense_weights(const DenseSource& dense, const Rig& deformed,
                                    const WeightSolveOptions& options);
// The same with its marker error limited, frame by frame, to (1 + marker_slack) × that of the
// marker fit on the same rig (solve_marker_weights with shape_regions, #K lists), by
// limit_marker_error (RetargetOptions::dense_marker_slack; +inf: the plain dense fit).
Eigen::MatrixXd solve_dense_weights(const DenseSource& dense, const ProportionMatch& match,
                                    const Rig& deformed,
                                    const std::vector<std::vector<int>>& shape_regions,
                                    const WeightSolveOptions& options, double marker_slack);

// Dense weights W (#F×#K) with each frame's marker error limited to (1 + marker_slack) × that of
// the marker fit on the same rig (limit_marker_error); what solve_dense_weights' second form does.
Eigen::MatrixXd limit_to_marker_fit(const ProportionMatch& match, const Rig& deformed,
                                    const std::vector<std::vector<int>>& shape_regions,
                                    const WeightSolveOptions& options, const Eigen::MatrixXd& W,
                                    double marker_slack);

// R #3M×#F: source marker deltas minus the deformed rig's prediction with W (#F×#K).
Eigen::MatrixXd marker_residuals(const ProportionMatch& match, const Rig& deformed,
                                 const Eigen::MatrixXd& W);

// The folds of every leave-markers-out validation (marker_folds).
inline constexpr int kHeldOutFolds = 5;

// Leave-markers-out validation of the marker solve on `deformed`: the markers are split into
// `folds` groups (every region's markers spread over all groups); per group every frame is solved
// again without those markers and the error is taken at them. Each marker is held out once, so
// per frame this is the marker error of a solve that never saw the marker it is measured at —
// the only evidence of accuracy away from the fitted markers a marker-only source gives.
// Shapes sculpted from marker residuals saw every marker, so on a supplemental rig the figure is
// somewhat optimistic. B #3M×#K: the region-masked marker basis (marker_basis with shape
// regions); relations #K: its shapes' limits and relations (resolve_shape_relations). Returns
// #F×(#R + 1): per region RMS, then the RMS over all markers.
Eigen::MatrixXd held_out_marker_errors(const ProportionMatch& match, const Eigen::MatrixXd& B,
                                       const WeightSolveOptions& options,
                                       const ShapeRelations& relations, int folds = kHeldOutFolds);
// The same validation per marker: #M×#F, the error at each marker in each frame from the solve
// that held it out (held_out_marker_errors' figures are these, as RMS per region and overall);
// 0 where the marker is dropped (it has no data there).
Eigen::MatrixXd held_out_marker_distances(const ProportionMatch& match, const Eigen::MatrixXd& B,
                                          const WeightSolveOptions& options,
                                          const ShapeRelations& relations,
                                          int folds = kHeldOutFolds);

// Fills every frame's held_out_* fields (core/retarget.hpp) from held_out_marker_errors on the
// base rig (the first `base_shapes` shapes of `deformed`) and on the whole of it. shape_regions
// #K lists for `deformed`.
void attach_held_out_errors(std::vector<FrameReport>& frames, const ProportionMatch& match,
                            const Rig& deformed, int base_shapes,
                            const std::vector<std::vector<int>>& shape_regions,
                            const WeightSolveOptions& options);

Weights make_weights(const Rig& rig, const std::vector<int>& frame_numbers,
                     const Eigen::MatrixXd& W);

// Stage 4: new shapes chosen by options.strategy from the base weights (#F×#K_base) and the
// spaces' problematic frames, added to both rigs (target and its warped twin).
struct Supplement {
  Rig target, deformed;                         // augmented
  std::vector<std::vector<int>> shape_regions;  // #K augmented
  std::vector<AddedShape> added;
};
// `dense` is needed for residuals = dense (and for the dense fit of greedy's re-solves); Auto is
// resolved for the match's source first.
Supplement add_supplemental_shapes(const ProportionMatch& match, const Rig& target,
                                   const Rig& deformed, std::vector<std::vector<int>> shape_regions,
                                   const std::vector<RegionExpressionSpace>& spaces,
                                   const Eigen::MatrixXd& base_weights,
                                   const RetargetOptions& options, const DenseSource* dense);

// The ground-truth target frames the report compares with: #F frames of #V×3, resident or read
// one at a time (`frame` is called from several threads at once, once per frame), so that a long
// truth need not be resident as a whole.
struct TruthFrames {
  int num_frames = 0;
  std::function<Positions(int f)> frame;
};
// The frames of a FullMesh `truth`, which must outlive the result.
TruthFrames resident_truth(const Animation& truth);

// Stage 6: per-frame errors. W_base #F×#K_base (its shapes the first of `target`), W_final
// #F×#K; R_* their marker residuals; `truth` the target frames or null. Throws InputError
// naming "truth" when its frame or vertex count does not match.
std::vector<FrameReport> frame_reports(const ProportionMatch& match,
                                       const std::vector<RegionExpressionSpace>& spaces,
                                       const Rig& target, const Eigen::MatrixXd& base_weights,
                                       const Eigen::MatrixXd& base_residuals,
                                       const Eigen::MatrixXd& final_weights,
                                       const Eigen::MatrixXd& final_residuals,
                                       const TruthFrames* truth);

}  // namespace fg
