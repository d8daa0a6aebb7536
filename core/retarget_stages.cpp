#include "core/retarget_stages.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/bounded_lsq.hpp"
#include "core/cluster_representatives.hpp"
#include "core/dense_expression_residual.hpp"
#include "core/error.hpp"
#include "core/error_stats.hpp"
#include "core/fresh_memory.hpp"
#include "core/head_stabilisation.hpp"
#include "core/limit_marker_error.hpp"
#include "core/marker_basis.hpp"
#include "core/marker_validation.hpp"
#include "core/mesh_symmetry.hpp"
#include "core/mesh_topology.hpp"
#include "core/region_assignment.hpp"
#include "core/retarget_options.hpp"
#include "core/rigid_fit.hpp"
#include "core/shape_weights.hpp"
#include "core/solve_without_markers.hpp"
#include "core/supplemental.hpp"

namespace fg {
namespace {

Positions gather_rows(const Positions& P, const std::vector<int>& rows) {
  Positions out(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = P.row(rows[i]);
  return out;
}

void require_neutral_frame(int neutral_frame, int frames) {
  if (neutral_frame < 0 || neutral_frame >= frames)
    throw InputError("neutral_frame " + std::to_string(neutral_frame) +
                     " is out of range (the source has " + std::to_string(frames) + " frames)");
}

// Bounded solve of every frame of D (#rows×#F) with basis B (#rows×#K, the shapes of `rig`),
// within the limits of the rig's description.
Eigen::MatrixXd solve_all_frames(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                 const WeightSolveOptions& o, const Rig& rig) {
  return solve_shape_weights(B, D, o, resolve_shape_relations(rig.description, rig.shape_names));
}

// The vertex weights of a dense fit (DenseSource::vertex_weights, #V) per row (#3V, x y z of
// each vertex), as given or (`root`) their square roots, the factors of the rows of B and D.
Eigen::VectorXd dense_row_weights(const Eigen::VectorXd& vertex_weights, bool root) {
  Eigen::VectorXd rows(3 * vertex_weights.size());
  for (Eigen::Index v = 0; v < vertex_weights.size(); ++v)
    rows.segment<3>(3 * v).setConstant(root ? std::sqrt(vertex_weights[v]) : vertex_weights[v]);
  return rows;
}

void check_vertex_weights(const DenseSource& dense) {
  const Eigen::Index n = dense.vertex_weights.size();
  if (n != 0 && 3 * n != dense.rows())
    throw InputError("dense fit: the vertex weights (dense_mask) have " + std::to_string(n) +
                     " entries, the rig " + std::to_string(dense.rows() / 3) + " vertices");
}

std::string frame_tag(int frame_number) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "f%04d", frame_number);
  return buf;
}

// The dense fit's normal equations, G = BᵀB (#K×#K) and C = BᵀD (#K×#F) for the dense basis B
// (the deformed rig's deltas, #3V×#K) and the dense source's deltas D: greedy adds one column per
// shape, and appending its row and column costs one pass over the new column instead of forming
// both products again for every re-solve.
struct DenseNormalEquations {
  Eigen::MatrixXd G, C;

  static Eigen::Map<const Eigen::VectorXd> column(const Positions& delta) {
    return {delta.data(), 3 * delta.rows()};
  }
  // With the dense source's vertex weights: G = BᵀMB and C = BᵀMD, M their #3V row diagonal.
  Eigen::VectorXd row_weights;  // empty: M = I

  // Column k of MB.
  Eigen::VectorXd weighted_column(const Rig& deformed, Eigen::Index k) const {
    const auto delta = column(deformed.deltas[static_cast<size_t>(k)]);
    return row_weights.size() ? Eigen::VectorXd(delta.cwiseProduct(row_weights)) : delta;
  }
  void build(const Rig& deformed, const DenseSource& dense) {
    check_vertex_weights(dense);
    row_weights = dense_row_weights(dense.vertex_weights, false);
    const Eigen::Index K = deformed.num_shapes();
    Eigen::MatrixXd MB(3 * static_cast<Eigen::Index>(deformed.num_vertices()), K);
    prepare_fresh_matrix(MB);
    for (Eigen::Index k = 0; k < K; ++k) MB.col(k) = weighted_column(deformed, k);
    G.resize(K, K);
    for (Eigen::Index k = 0; k < K; ++k) fill_gram_row(deformed, k, MB.col(k));
    C = dense.project(MB);  // one pass over the source frames for every shape
  }
  // Shape k of `deformed` (its columns 0..k−1 already in).
  void append(const Rig& deformed, Eigen::Index k, const DenseSource& dense) {
    const Eigen::VectorXd b = weighted_column(deformed, k);
    G.conservativeResize(k + 1, k + 1);
    fill_gram_row(deformed, k, b);
    C.conservativeResize(k + 1, dense.num_frames());
    C.row(k) = dense.project(b).row(0);
  }
  // Row and column k of G from column k of MB.
  void fill_gram_row(const Rig& deformed, Eigen::Index k,
                     const Eigen::Ref<const Eigen::VectorXd>& b) {
    for (Eigen::Index j = 0; j <= k; ++j)
      G(k, j) = G(j, k) = b.dot(column(deformed.deltas[static_cast<size_t>(j)]));
  }
  // The bounded dense fit of every frame from G and C alone: a #K×#K square root S of G
  // (SᵀS = G) and data E with SᵀE = C pose the same problem as B and D (same Gram matrix, same
  // linear term), so solve_all_frames returns the same minimisers.
  Eigen::MatrixXd solve(const WeightSolveOptions& options, const Rig& deformed) const {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(G);
    const Eigen::VectorXd values = eigen.eigenvalues();
    const double floor = 1e-14 * std::max(values.maxCoeff(), 0.0);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(G.rows(), G.cols());
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(G.rows(), C.cols());
    const Eigen::MatrixXd VtC = eigen.eigenvectors().transpose() * C;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      if (!(values(i) > floor)) continue;  // C has no part along a null direction of G
      const double root = std::sqrt(values(i));
      S.row(i) = root * eigen.eigenvectors().col(i).transpose();
      E.row(i) = VtC.row(i) / root;
    }
    return solve_all_frames(S, E, options, deformed);
  }
};

Eigen::MatrixXd observed_marker_data(const ProportionMatch& m, const Eigen::MatrixXd& B,
                                     const WeightSolveOptions& options,
                                     const ShapeRelations& relations);
Eigen::MatrixXd observed_marker_mask(const ProportionMatch& m);

// The supplemental stage's working state: the growing rigs and the sculptors built on first use.
struct Sculpting {
  const ProportionMatch& m;
  const RetargetOptions& o;
  const DenseSource* dense;
  Supplement& out;
  std::vector<std::optional<RegionSculptor>> sculptors;
  std::map<std::pair<int, int>, RegionSculptor> fold_sculptors;  // (region, fold): validated greedy

  const RegionSculptor& sculptor_for(int r) {
    auto& slot = sculptors[static_cast<size_t>(r)];
    if (slot) return *slot;
    const Mesh& rest = out.target.neutral;
    const std::vector<int> region_vertices = m.vertex_regions.vertices_of(r);
    const std::vector<int>& region_markers = m.regions.markers[static_cast<size_t>(r)];
    std::vector<int> constrained;
    if (o.residuals == ResidualMode::Markers) {
      for (int mk : region_markers)
        constrained.push_back(m.marker_vertices[static_cast<size_t>(mk)]);
    } else {
      std::vector<char> inside(static_cast<size_t>(rest.num_vertices()), 0);
      for (int v : region_vertices) inside[static_cast<size_t>(v)] = 1;
      std::vector<int> outside;
      for (int v = 0; v < rest.num_vertices(); ++v)
        if (!inside[static_cast<size_t>(v)]) outside.push_back(v);
      const std::vector<int> hops =
          ring_distance(vertex_adjacency(rest), outside, o.dense_border_rings);
      for (int v : region_vertices)
        if (hops[static_cast<size_t>(v)] < 0) constrained.push_back(v);
      // The region's markers always carry their residual, even inside the border band.
      for (int mk : region_markers) {
        const int v = m.marker_vertices[static_cast<size_t>(mk)];
        if (hops[static_cast<size_t>(v)] >= 0) constrained.push_back(v);
      }
      std::sort(constrained.begin(), constrained.end());
      constrained.erase(std::unique(constrained.begin(), constrained.end()), constrained.end());
    }
    if (constrained.empty())
      throw InputError("region '" + m.regions.names[static_cast<size_t>(r)] +
                       "' has no vertex to prescribe a residual on");
    slot.emplace(make_region_sculptor(rest, r, region_vertices, constrained, o.shell));
    return *slot;
  }

  // One new shape for frame f and region r from weights W (#F×#K of out.deformed) whose marker
  // residuals are R (#3M×#F).
  void add_shape(const Eigen::MatrixXd& W, const Eigen::MatrixXd& R, int f, int r) {
    const Positions delta = o.residuals == ResidualMode::Markers
                                ? marker_shape(R.col(f), r, out.deformed.num_shapes(),
                                               m.regions.markers[static_cast<size_t>(r)], -1)
                                : dense_shape(W, f, r);
    append(delta, warped(delta), R, f, r);
  }

  // The dense residual brought back by the inverse warp and spread by the region's shell.
  Positions dense_shape(const Eigen::MatrixXd& W, int f, int r) {
    const RegionSculptor& sculptor = sculptor_for(r);
    Positions predicted = Positions::Zero(out.deformed.num_vertices(), 3);
    // W may predate shapes added since (per_frame and clustered build every shape from the base
    // solve): only its own columns take part.
    for (int k = 0; k < static_cast<int>(W.cols()); ++k)
      if (W(f, k) != 0.0) predicted += W(f, k) * out.deformed.deltas[static_cast<size_t>(k)];
    const Positions source_delta =
        m.source->frames[static_cast<size_t>(f)] - m.source_points.neutral_mesh;
    return sculpt_supplemental_delta(sculptor, m.warp, m.swapped,
                                     dense_expression_residual(dense->correspondence, source_delta,
                                                               predicted, sculptor.constrained));
  }

  // A target delta (#V×3) on the deformed rig: its warped twin, the regions it acts in
  // (shape_regions_of, by marker energy, as every later solve assigns them) and its masked
  // marker column (#3M).
  struct Warped {
    Positions twin;
    std::vector<int> regions;
    Eigen::VectorXd column;
  };
  Warped warped(const Positions& delta) const {
    Warped w;
    w.twin = warp_delta(m.warp, out.target.neutral.V, out.deformed.neutral.V, delta);
    w.regions = shape_regions_of(w.twin, m.marker_vertices, m.regions, o.shared_region_fraction);
    w.column = marker_basis_column(w.twin, m.marker_vertices, m.regions, &w.regions);
    return w;
  }

  // Appends the shape made from frame f and region r to both rigs and the record.
  void append(const Positions& delta, const Warped& twin, const Eigen::MatrixXd& R, int f, int r) {
    const int frame_number = m.frame_numbers()[static_cast<size_t>(f)];
    const std::string& region = m.regions.names[static_cast<size_t>(r)];
    const std::string base_name = o.shape_prefix + "_" + region + "_" + frame_tag(frame_number);
    std::string name = base_name;
    for (int n = 2; out.target.find_shape(name) >= 0; ++n)
      name = base_name + "_" + std::to_string(n);
    append_to_rigs(name, delta, twin.twin, twin.regions);

    AddedShape added;
    added.name = name;
    added.region = region;
    added.frame = f;
    added.frame_number = frame_number;
    added.residual_rms =
        marker_error_stats(R.col(f), m.regions.markers[static_cast<size_t>(r)]).rms;
    out.added.push_back(added);
  }

  // `regions`: shape_regions_of the twin, by marker energy, as every later solve (NNLS Solve)
  // assigns it: a shell shape stays in its region, a mix of the rig's shapes may reach the next
  // one.
  void append_to_rigs(const std::string& name, const Positions& delta, const Positions& twin,
                      std::vector<int> regions) {
    out.target.add_shape_delta(name, delta, "supplemental shape");
    out.deformed.add_shape_delta(name, twin, "supplemental shape");
    out.shape_regions.push_back(std::move(regions));
  }

  // The mirror images of the rig's shapes that it lacks (missing_mirror_shapes), each kept only
  // if the leave-markers-out error of the whole shot (held_out_marker_distances, summed over
  // markers and frames) falls with it. An image was made from none of the markers, so the held-out
  // markers judge it fairly: its one new weight per frame is all it fits. Candidates are tried
  // best first (each scored alone), and each one kept must lower the error of the rig with the
  // ones kept before it. Returns whether any was kept.
  bool add_mirror_shapes() {
    const int base_shapes = out.target.num_shapes();
    const MeshSymmetry symmetry = find_mesh_symmetry(out.target.neutral);
    std::vector<MirrorCandidate> candidates = missing_mirror_shapes(out.target, symmetry);
    if (candidates.empty()) return false;
    const WeightSolveOptions so = weight_solve_options(o, m);
    struct Scored {
      size_t candidate;
      Warped shape;
      double error;
    };
    Eigen::MatrixXd B = marker_basis(out.deformed, m.marker_vertices, m.regions, out.shape_regions);
    std::vector<std::string> names = out.deformed.shape_names;
    auto held_out_error = [&](const Eigen::MatrixXd& basis, const std::vector<std::string>& n) {
      return held_out_marker_distances(m, basis, so,
                                       resolve_shape_relations(out.deformed.description, n))
          .squaredNorm();
    };
    auto with_column = [](const Eigen::MatrixXd& basis, const Eigen::VectorXd& column) {
      Eigen::MatrixXd wider(basis.rows(), basis.cols() + 1);
      wider << basis, column;
      return wider;
    };
    double current = held_out_error(B, names);
    std::vector<Scored> scored;
    for (size_t i = 0; i < candidates.size(); ++i) {
      Warped shape = warped(candidates[i].delta);
      if (!(shape.column.squaredNorm() > 0)) continue;  // moves no marker: nothing could judge it
      std::vector<std::string> trial_names = names;
      trial_names.push_back(candidates[i].name);
      const double error = held_out_error(with_column(B, shape.column), trial_names);
      if (error < current) scored.push_back({i, std::move(shape), error});
    }
    std::sort(scored.begin(), scored.end(),
              [](const Scored& a, const Scored& b) { return a.error < b.error; });
    bool kept_any = false;  // until one is kept, a candidate's error is its score alone
    for (Scored& c : scored) {
      const MirrorCandidate& candidate = candidates[c.candidate];
      std::vector<std::string> trial_names = names;
      trial_names.push_back(candidate.name);
      Eigen::MatrixXd trial = with_column(B, c.shape.column);
      const double error = kept_any ? held_out_error(trial, trial_names) : c.error;
      if (!(error < current)) continue;
      kept_any = true;
      current = error;
      B = std::move(trial);
      names = std::move(trial_names);
      append_to_rigs(candidate.name, candidate.delta, c.shape.twin, c.shape.regions);
      AddedShape added;
      added.name = candidate.name;
      added.mirror_of = out.target.shape_names[static_cast<size_t>(candidate.source_shape)];
      const std::vector<int>& regions = out.shape_regions.back();
      if (!regions.empty()) added.region = m.regions.names[static_cast<size_t>(regions.front())];
      out.added.push_back(added);
    }
    return out.target.num_shapes() > base_shapes;
  }

  // Greedy with marker residuals, validated (RetargetOptions::validate_shapes): each round, the
  // worst frame of every region that still needs a shape is a candidate; in each fold of the
  // leave-markers-out split the candidate is built from that fold's own residual at its kept
  // markers, and the shot is solved again with it. The candidate that lowers the error at the
  // held-out markers most is added, built from every marker the same way; the rounds end when no
  // candidate lowers it (or at max_new_shapes). The marker field builds them (marker_shape); a mix
  // takes only the rig's shapes from before this step, so no fold's shape is built from another
  // fold's markers.
  // The folds are spatial blocks (blocked_marker_folds): a shape built from a marker's neighbours
  // on the same contour predicts it well whatever it does between the contours, so interleaved
  // folds judge sculpted shapes too kindly (on the tuning pairs they kept 14–24 shapes where
  // blocks keep 5–11 for the same full-face error).
  template <class NeedsShape>
  void add_validated_greedy_shapes(Eigen::MatrixXd W, const NeedsShape& needs_shape) {
    const WeightSolveOptions so = weight_solve_options(o, m);
    const int R = m.regions.size();
    const int prior_shapes = out.deformed.num_shapes();
    const Eigen::MatrixXd B =
        marker_basis(out.deformed, m.marker_vertices, m.regions, out.shape_regions);
    std::vector<std::string> names = out.deformed.shape_names;
    const ShapeRelations relations = resolve_shape_relations(out.deformed.description, names);
    MarkerCrossValidation validation(
        observed_marker_data(m, B, so, relations), observed_marker_mask(m),
        blocked_marker_folds(m.source_points.neutral, m.regions.markers, o.validation_folds), B,
        relations, so);
    Eigen::MatrixXd Rm = marker_residuals(m, out.deformed, W);
    std::set<std::pair<int, int>> tried;
    for (int n = 0; n < o.max_new_shapes; ++n) {
      names.push_back(o.shape_prefix + "_candidate");
      const ShapeRelations wider = resolve_shape_relations(out.deformed.description, names);
      double best = validation.error();
      int best_f = -1, best_r = -1;
      std::optional<MarkerCrossValidation::Trial> best_trial;
      for (int r = 0; r < R; ++r) {
        const int f = worst_untried_frame(Rm, r, tried, needs_shape);
        if (f < 0) continue;
        tried.insert({f, r});
        std::vector<Eigen::VectorXd> columns;
        for (int k = 0; k < validation.folds(); ++k)
          columns.push_back(
              fold_shape_column(validation.residual(k, f), r, prior_shapes, validation, k));
        MarkerCrossValidation::Trial trial = validation.trial(columns, wider);
        if (trial.error() < best) {
          best = trial.error();
          best_f = f;
          best_r = r;
          best_trial = std::move(trial);
        }
      }
      names.pop_back();
      if (best_f < 0) break;
      validation.add(std::move(*best_trial));
      const std::vector<int>& markers = m.regions.markers[static_cast<size_t>(best_r)];
      const Positions delta = marker_shape(Rm.col(best_f), best_r, prior_shapes, markers, -1);
      append(delta, warped(delta), Rm, best_f, best_r);
      names.push_back(out.deformed.shape_names.back());
      W = solve();
      Rm = marker_residuals(m, out.deformed, W);
    }
  }

  // The frame of region r with the largest marker residual (Rm #3M×#F) that needs a shape and
  // was not tried, or -1.
  template <class NeedsShape>
  int worst_untried_frame(const Eigen::MatrixXd& Rm, int r,
                          const std::set<std::pair<int, int>>& tried,
                          const NeedsShape& needs_shape) const {
    double worst = -1;
    int pick = -1;
    for (int f = 0; f < m.num_frames(); ++f) {
      const double e = marker_error_stats(Rm.col(f), m.regions.markers[static_cast<size_t>(r)]).rms;
      if (e > worst && !tried.count({f, r}) && needs_shape(Rm, f, r)) {
        worst = e;
        pick = f;
      }
    }
    return pick;
  }

  // The target delta (#V×3) made from region r's residual (#3M, at every marker; only `markers`
  // are read) by the marker field: the best non-negative mix of the first `prior_shapes` shapes
  // acting in r, or the shell constrained at `markers` alone (one sculptor per fold, -1: all).
  Positions marker_shape(const Eigen::VectorXd& residual, int r, int prior_shapes,
                         const std::vector<int>& markers, int fold) {
    if (o.marker_field == MarkerField::Shell) {
      const RegionSculptor* sculptor = &sculptor_for(r);
      if (fold >= 0) {
        auto slot = fold_sculptors.find({r, fold});
        if (slot == fold_sculptors.end()) {
          std::vector<int> constrained;
          for (int mk : markers) constrained.push_back(m.marker_vertices[static_cast<size_t>(mk)]);
          slot =
              fold_sculptors
                  .emplace(std::pair{r, fold}, make_region_sculptor(out.target.neutral, r,
                                                                    m.vertex_regions.vertices_of(r),
                                                                    constrained, o.shell))
                  .first;
        }
        sculptor = &slot->second;
      }
      return sculpt_supplemental_delta(*sculptor, m.warp, m.swapped,
                                       marker_rows(residual, markers));
    }
    std::vector<int> vertices, shapes;
    for (int mk : markers) vertices.push_back(m.marker_vertices[static_cast<size_t>(mk)]);
    for (int k = 0; k < prior_shapes; ++k) {
      const std::vector<int>& mine = out.shape_regions[static_cast<size_t>(k)];
      if (std::find(mine.begin(), mine.end(), r) != mine.end()) shapes.push_back(k);
    }
    return target_delta_field(out.target, out.deformed, shapes, vertices,
                              marker_rows(residual, markers), o.l2);
  }

  // The masked marker column (#3M) of fold k's version of a candidate: marker_shape from region
  // r's markers that the fold keeps; zero if it keeps none of them.
  Eigen::VectorXd fold_shape_column(const Eigen::VectorXd& residual, int r, int prior_shapes,
                                    const MarkerCrossValidation& validation, int fold) {
    std::vector<int> markers;
    for (int mk : m.regions.markers[static_cast<size_t>(r)])
      if (!validation.held_out(mk, fold)) markers.push_back(mk);
    if (markers.empty()) return Eigen::VectorXd::Zero(3 * m.markers.size());
    return warped(marker_shape(residual, r, prior_shapes, markers, fold)).column;
  }

  // The solve after the base one: the dense fit when asked for (from the normal equations kept up
  // to date with the rig), else at the markers.
  Eigen::MatrixXd solve() {
    if (o.residuals == ResidualMode::Dense && o.dense_fit) {
      if (normal.G.rows() == 0) normal.build(out.deformed, *dense);
      for (Eigen::Index k = normal.G.rows(); k < out.deformed.num_shapes(); ++k)
        normal.append(out.deformed, k, *dense);
      const WeightSolveOptions so = weight_solve_options(o, m);
      return limit_to_marker_fit(m, out.deformed, out.shape_regions, so,
                                 normal.solve(so, out.deformed), o.dense_marker_slack);
    }
    return solve_marker_weights(m, out.deformed, out.shape_regions, weight_solve_options(o, m));
  }

  DenseNormalEquations normal;
};

// SourceMarkers::dropped of a marker capture: the frames of every gap the reader dropped
// (MarkerGapFill "dropped"), for each marker of the set reading that source marker.
std::vector<std::vector<int>> dropped_markers(const Animation& anim, const MarkerSet& markers) {
  std::vector<std::vector<int>> dropped(static_cast<size_t>(anim.num_frames()));
  bool any = false;
  for (const MarkerGapFill& fill : anim.gap_fills) {
    if (fill.method != "dropped") continue;
    for (int mk = 0; mk < markers.size(); ++mk) {
      if (markers.markers[static_cast<size_t>(mk)].source_marker != fill.marker) continue;
      for (int f = 0; f < anim.num_frames(); ++f) {
        const int number = anim.frame_numbers[static_cast<size_t>(f)];
        if (number < fill.first_frame || number > fill.last_frame) continue;
        dropped[static_cast<size_t>(f)].push_back(mk);
        any = true;
      }
    }
  }
  if (!any) return {};
  for (std::vector<int>& frame : dropped) {
    std::sort(frame.begin(), frame.end());
    frame.erase(std::unique(frame.begin(), frame.end()), frame.end());
  }
  return dropped;
}

// m.D with every dropped marker's entries (SourceMarkers::dropped) replaced by what the basis B
// (#3M×#K) predicts there from the frame's other markers: each frame with dropped markers is
// solved without their rows (frames with the same dropped set in one batch) and B·w fills them.
// A per-frame solve on the result is then the solve without those markers (the filled rows add a
// term that is zero, with zero gradient, at its minimiser; up to the l2 prior's scale, which
// follows BᵀB); temporal and spacetime solves see the filled values as data.
Eigen::MatrixXd observed_marker_data(const ProportionMatch& m, const Eigen::MatrixXd& B,
                                     const WeightSolveOptions& options,
                                     const ShapeRelations& relations) {
  const std::vector<std::vector<int>>& dropped = m.source_points.dropped;
  if (dropped.empty()) return m.D;
  std::map<std::vector<int>, std::vector<int>> frames_of = frames_by_left_out_markers(dropped);
  frames_of.erase(std::vector<int>{});  // frames with every marker keep their data
  WeightSolveOptions per_frame = options;
  per_frame.temporal = per_frame.smoothing = per_frame.smoothing_first = 0;
  per_frame.smoothing_hz = 0;
  Eigen::MatrixXd D = m.D;
  for (const auto& [markers, frames] : frames_of) {
    const Eigen::MatrixXd predicted =
        B * solve_without_markers(B, m.D, markers, frames, per_frame, relations).transpose();
    for (size_t i = 0; i < frames.size(); ++i)
      for (int mk : markers)
        D.block(3 * mk, frames[i], 3, 1) =
            predicted.block(3 * mk, static_cast<Eigen::Index>(i), 3, 1);
  }
  return D;
}

// #M×#F: 1 where a marker has data in a frame, 0 where it is dropped (SourceMarkers::dropped).
Eigen::MatrixXd observed_marker_mask(const ProportionMatch& m) {
  Eigen::MatrixXd observed = Eigen::MatrixXd::Ones(m.markers.size(), m.num_frames());
  const std::vector<std::vector<int>>& dropped = m.source_points.dropped;
  for (size_t f = 0; f < dropped.size(); ++f)
    for (int mk : dropped[f]) observed(mk, static_cast<Eigen::Index>(f)) = 0;
  return observed;
}

// The markers with data in frame f (all of them, as an empty list, when none is dropped there).
std::vector<int> observed_markers(const ProportionMatch& m, int f) {
  const std::vector<std::vector<int>>& dropped = m.source_points.dropped;
  if (dropped.empty() || dropped[static_cast<size_t>(f)].empty()) return {};
  std::vector<int> kept;
  for (int mk = 0; mk < m.markers.size(); ++mk)
    if (!std::binary_search(dropped[static_cast<size_t>(f)].begin(),
                            dropped[static_cast<size_t>(f)].end(), mk))
      kept.push_back(mk);
  return kept;
}

}  // namespace

SourceMarkerOptions source_marker_options(const RetargetOptions& o) {
  return {o.neutral_frame, o.neutral_markers, o.stable_markers, o.expression_stabilisation};
}

namespace {

// Per frame of `capture` and marker of `markers`: 1 where the capture has data, 0 inside a gap
// longer than max_gap (dropped_markers). #F×#M.
Eigen::MatrixXi neutral_capture_data(const Animation& capture, const MarkerSet& markers) {
  Eigen::MatrixXi has = Eigen::MatrixXi::Ones(capture.num_frames(), markers.size());
  const std::vector<std::vector<int>> dropped = dropped_markers(capture, markers);
  for (size_t f = 0; f < dropped.size(); ++f)
    for (int mk : dropped[f]) has(static_cast<Eigen::Index>(f), mk) = 0;
  return has;
}

// The mean of the frames, each rigidly fitted (over the markers it shares with `reference`, whose
// NaN rows are markers it lacks) onto `reference`; frames that cannot be fitted (fewer than 3
// shared markers, collinear ones) are left out. #M×3; a marker without data in any frame kept is
// NaN.
Positions aligned_mean(const std::vector<Positions>& frames, const Eigen::MatrixXi& has,
                       const Positions& reference) {
  const Eigen::Index M = reference.rows();
  Positions sum = Positions::Zero(M, 3);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(M);
  for (size_t f = 0; f < frames.size(); ++f) {
    std::vector<int> shared;
    for (Eigen::Index m = 0; m < M; ++m)
      if (has(static_cast<Eigen::Index>(f), m) && reference.row(m).allFinite())
        shared.push_back(static_cast<int>(m));
    Positions from(static_cast<Eigen::Index>(shared.size()), 3), to(from.rows(), 3);
    for (size_t i = 0; i < shared.size(); ++i) {
      from.row(static_cast<Eigen::Index>(i)) = frames[f].row(shared[i]);
      to.row(static_cast<Eigen::Index>(i)) = reference.row(shared[i]);
    }
    Positions aligned;
    try {
      aligned = fit_rigid(from, to).apply(frames[f]);
    } catch (const InputError&) {
      continue;
    }
    for (Eigen::Index m = 0; m < M; ++m)
      if (has(static_cast<Eigen::Index>(f), m)) sum.row(m) += aligned.row(m), count[m] += 1;
  }
  for (Eigen::Index m = 0; m < M; ++m)
    sum.row(m) = count[m] > 0 ? Eigen::RowVector3d(sum.row(m) / count[m])
                              : Eigen::RowVector3d::Constant(std::nan(""));
  return sum;
}

}  // namespace

Positions neutral_capture_markers(const Animation& capture, const MarkerSet& markers,
                                  const std::string& source) {
  if (capture.kind != Animation::Kind::MarkersOnly)
    throw InputError(source + ": a neutral capture must be a marker capture (.csv / .trc)");
  if (capture.frames.empty()) throw InputError(source + ": the neutral capture has no frames");
  std::vector<int> rows;
  for (const Marker& marker : markers.markers) {
    rows.push_back(capture.find_marker(marker.source_marker));
    if (rows.back() < 0)
      throw InputError(source + ": the neutral capture has no marker '" + marker.source_marker +
                       "' (marker '" + marker.name + "' of markers.json)");
  }
  const Eigen::MatrixXi has = neutral_capture_data(capture, markers);
  std::vector<Positions> frames;
  for (const Positions& frame : capture.frames) {
    Positions picked(markers.size(), 3);
    for (int m = 0; m < markers.size(); ++m) picked.row(m) = frame.row(rows[size_t(m)]);
    frames.push_back(std::move(picked));
  }
  for (int m = 0; m < markers.size(); ++m)
    if (has.col(m).sum() == 0)
      throw InputError(source + ": the neutral capture has no data for marker '" +
                       markers.markers[static_cast<size_t>(m)].source_marker +
                       "' in any frame (gaps longer than max_gap)");
  if (frames.size() == 1) return frames[0];
  // A neutral take: its frames, the head moving a little, fitted onto the first one's and then
  // onto their mean (generalised Procrustes, two passes) and averaged marker by marker. The
  // noise of each marker falls as 1/√frames; a single frame's noise would be a constant offset
  // in every solved frame that no smoothing removes.
  Positions first = frames[0];
  for (int m = 0; m < markers.size(); ++m)
    if (!has(0, m)) first.row(m).setConstant(std::nan(""));
  const Positions mean = aligned_mean(frames, has, aligned_mean(frames, has, first));
  for (int m = 0; m < markers.size(); ++m)
    if (!mean.row(m).allFinite())
      throw InputError(source +
                       ": no frame of the neutral capture could be aligned with data "
                       "for marker '" +
                       markers.markers[static_cast<size_t>(m)].source_marker + "'");
  return mean;
}

WeightSolveOptions weight_solve_options(const RetargetOptions& o, const ProportionMatch& m) {
  check_smoothing_hz(o.smoothing_hz);
  const bool full_mesh = m.source->kind == Animation::Kind::FullMesh;
  if (o.smoothing_hz == kAutoSmoothing && !full_mesh)
    throw InputError(
        "smoothing_hz: auto (-1) is chosen by the marker solve on the base rig; this stage was "
        "given no cutoff");
  WeightSolveOptions w;
  w.l2 = o.l2;
  w.temporal = o.temporal;
  w.exclusive = o.exclusive;
  w.symmetry = o.symmetry;
  w.smoothing_hz = std::max(o.smoothing_hz, 0.0);
  w.robust_smoothing = o.robust_smoothing;
  w.lookahead = o.lookahead;
  w.fps = m.source->fps;
  return w;
}

SourceMarkers source_markers(const Animation& anim, const Mesh* source_neutral,
                             const MarkerSet& markers, const SourceMarkerOptions& o) {
  const int F = anim.num_frames();
  if (F == 0) throw InputError("source: the animation has no frames");
  SourceMarkers out;
  std::vector<int> rows;
  if (anim.kind == Animation::Kind::FullMesh) {
    for (const Marker& mk : markers.markers) {
      if (mk.source_vertex < 0)
        throw InputError("markers.json: marker '" + mk.name +
                         "' has no source_vertex, but the source is a full-mesh animation");
      if (mk.source_vertex >= anim.points_per_frame())
        throw InputError("markers.json: marker '" + mk.name + "' source_vertex " +
                         std::to_string(mk.source_vertex) + " is out of range (the source has " +
                         std::to_string(anim.points_per_frame()) + " vertices)");
      rows.push_back(mk.source_vertex);
    }
    if (source_neutral) {
      if (source_neutral->num_vertices() != anim.points_per_frame())
        throw InputError(
            "source/neutral.obj has " + std::to_string(source_neutral->num_vertices()) +
            " vertices but the source frames have " + std::to_string(anim.points_per_frame()));
      out.neutral_mesh = source_neutral->V;
    } else {
      require_neutral_frame(o.neutral_frame, F);
      out.neutral_mesh = anim.frames[static_cast<size_t>(o.neutral_frame)];
    }
    out.neutral = gather_rows(out.neutral_mesh, rows);
    for (const Positions& frame : anim.frames) out.frames.push_back(gather_rows(frame, rows));
    return out;
  }

  for (const Marker& mk : markers.markers) {
    const int row = anim.find_marker(mk.source_marker);
    if (mk.source_marker.empty() || row < 0)
      throw InputError("markers.json: marker '" + mk.name + "' names source marker '" +
                       mk.source_marker + "', which the source capture does not have");
    rows.push_back(row);
  }
  for (const Positions& frame : anim.frames) out.frames.push_back(gather_rows(frame, rows));
  out.dropped = dropped_markers(anim, markers);
  if (o.neutral_markers) {
    if (o.neutral_markers->rows() != markers.size())
      throw InputError("neutral_markers has " + std::to_string(o.neutral_markers->rows()) +
                       " rows for " + std::to_string(markers.size()) + " markers");
    require_finite(*o.neutral_markers, "neutral_markers");
    out.neutral = *o.neutral_markers;
  } else {
    require_neutral_frame(o.neutral_frame, F);
    if (!out.dropped.empty() && !out.dropped[static_cast<size_t>(o.neutral_frame)].empty())
      throw InputError(
          "neutral_frame " + std::to_string(o.neutral_frame) + ": marker '" +
          markers.markers[static_cast<size_t>(out.dropped[static_cast<size_t>(o.neutral_frame)][0])]
              .name +
          "' has no data in that frame (a gap longer than max_gap); choose another neutral frame");
    out.neutral = out.frames[static_cast<size_t>(o.neutral_frame)];
  }
  if (!o.stable_markers.empty()) {
    std::vector<int> stable;
    for (const std::string& name : o.stable_markers) {
      int found = -1;
      for (int i = 0; i < markers.size(); ++i)
        if (markers.markers[static_cast<size_t>(i)].name == name) found = i;
      if (found < 0) throw InputError("stable_markers: no marker is named '" + name + "'");
      stable.push_back(found);
    }
    out.stable = stable;
    if (o.expression_stabilisation)
      out.captured = out.frames;  // match_proportions refits from these
    out.frames = remove_rigid_motion(out.frames, out.neutral, stable, {}, out.dropped);
  }
  return out;
}

namespace {

// #3M×#K: the deltas of the warped target (T(n + d) − T(n)) at the marker vertices.
Eigen::MatrixXd warped_marker_deltas(const Rig& target, const ProportionMatch& m) {
  const Positions rest = gather_rows(target.neutral.V, m.marker_vertices);
  const Positions warped_rest = apply_tps(m.warp, rest);
  Eigen::MatrixXd B(3 * rest.rows(), target.num_shapes());
  for (int k = 0; k < target.num_shapes(); ++k) {
    const Positions twin =
        warp_delta(m.warp, rest, warped_rest,
                   gather_rows(target.deltas[static_cast<size_t>(k)], m.marker_vertices));
    B.col(k) = Eigen::Map<const Eigen::VectorXd>(twin.data(), twin.size());
  }
  return B;
}

// The match's frames with the head motion removed again, the target's expression taken into
// account (stabilise_with_expression from the captured frames, with the warped target's marker
// deltas and a per-frame solve).
void stabilise_frames_with_expression(ProportionMatch& m, const Rig& target) {
  SourceMarkers& p = m.source_points;
  p.frames =
      stabilise_with_expression(
          p.captured, p.neutral, p.stable, p.dropped, warped_marker_deltas(target, m),
          resolve_shape_relations(target.description, target.shape_names), WeightSolveOptions{})
          .frames;
  m.D = marker_delta_columns(p.frames, p.neutral);
}

}  // namespace

ProportionMatch match_proportions(const Rig& target, const MarkerSet& markers,
                                  std::shared_ptr<const Animation> source,
                                  std::optional<Mesh> source_neutral,
                                  const SourceMarkerOptions& source_options,
                                  const TpsOptions& tps_options) {
  if (!source) throw InputError("source: no animation");
  target.validate("target");
  source->validate("source");
  markers.validate("markers.json", -1, target.num_vertices());
  if (target.num_shapes() == 0) throw InputError("target: the rig has no shapes");

  ProportionMatch m;
  m.markers = markers;
  m.regions = marker_regions(markers);
  m.marker_vertices = markers.target_vertices();
  m.source_points =
      source_markers(*source, source_neutral ? &*source_neutral : nullptr, markers, source_options);
  m.source = std::move(source);
  m.source_neutral = std::move(source_neutral);
  m.D = marker_delta_columns(m.source_points.frames, m.source_points.neutral);
  m.warp = fit_tps(gather_rows(target.neutral.V, m.marker_vertices), m.source_points.neutral,
                   tps_options);
  m.swapped = fit_swapped_tps(m.warp);
  m.vertex_regions = target_vertex_regions(target, markers, m.regions);
  if (!m.source_points.captured.empty()) stabilise_frames_with_expression(m, target);
  return m;
}

bool can_stabilise_with_expression(const ProportionMatch& match) {
  return !match.source_points.stable.empty() && match.source_points.captured.empty();
}

ProportionMatch stabilise_match_with_expression(const ProportionMatch& rigid, const Rig& target) {
  if (!can_stabilise_with_expression(rigid)) return rigid;
  SourceMarkerOptions o;
  o.neutral_markers = rigid.source_points.neutral;  // as the match took it, whichever way
  for (int i : rigid.source_points.stable)
    o.stable_markers.push_back(rigid.markers.markers[static_cast<size_t>(i)].name);
  o.expression_stabilisation = true;
  ProportionMatch m = rigid;
  m.source_points = source_markers(*rigid.source, nullptr, rigid.markers, o);
  stabilise_frames_with_expression(m, target);
  return m;
}

ResidualMode resolve_residual_mode(const ProportionMatch& match, const Rig& target,
                                   ResidualMode mode) {
  return resolve_residual_mode(mode, match.source->kind, match.source_neutral.has_value(),
                               match.source->points_per_frame(), target.num_vertices());
}

Rig with_match_regions(Rig rig, const ProportionMatch& match) {
  rig.regions = match.vertex_regions;
  return rig;
}

Rig deform_rig(const ProportionMatch& match, const Rig& target_with_regions) {
  return warp_rig(match.warp, target_with_regions);
}

std::vector<RegionExpressionSpace> compare_region_spaces(const ProportionMatch& m,
                                                         const Rig& deformed,
                                                         double variance_kept) {
  ExpressionSpaceOptions eo;
  eo.variance_kept = variance_kept;
  const Eigen::MatrixXd source_rows = m.D.transpose();  // #F×3M
  std::vector<RegionExpressionSpace> spaces;
  for (int r = 0; r < m.regions.size(); ++r) {
    const std::vector<int>& ms = m.regions.markers[static_cast<size_t>(r)];
    std::vector<int> vertices;
    for (int mk : ms) vertices.push_back(m.marker_vertices[static_cast<size_t>(mk)]);
    const std::vector<int> cols = m.regions.rows(r);
    Eigen::MatrixXd region_source(source_rows.rows(), static_cast<Eigen::Index>(cols.size()));
    for (size_t j = 0; j < cols.size(); ++j)
      region_source.col(static_cast<Eigen::Index>(j)) = source_rows.col(cols[j]);
    RegionExpressionSpace space =
        compare_expression_space(shape_marker_deltas(deformed, vertices), region_source, eo);
    space.region = m.regions.names[static_cast<size_t>(r)];
    space.markers = ms;
    spaces.push_back(std::move(space));
  }
  return spaces;
}

SmoothingCutoffChoice resolve_smoothing_cutoff(const ProportionMatch& m, const Rig& deformed,
                                               const std::vector<std::vector<int>>& shape_regions,
                                               const RetargetOptions& o) {
  check_smoothing_hz(o.smoothing_hz);
  SmoothingCutoffChoice choice;
  if (o.smoothing_hz != kAutoSmoothing || m.source->kind == Animation::Kind::FullMesh) {
    choice.hz = std::max(o.smoothing_hz, 0.0);
    return choice;
  }
  RetargetOptions unsmoothed = o;
  unsmoothed.smoothing_hz = 0;
  const WeightSolveOptions so = weight_solve_options(unsmoothed, m);
  const Eigen::MatrixXd B = marker_basis(deformed, m.marker_vertices, m.regions, shape_regions);
  const ShapeRelations relations =
      resolve_shape_relations(deformed.description, deformed.shape_names);
  return choose_smoothing_cutoff(B, observed_marker_data(m, B, so, relations),
                                 observed_marker_mask(m), so, relations);
}

Eigen::MatrixXd solve_marker_weights(const ProportionMatch& m, const Rig& deformed,
                                     const std::vector<std::vector<int>>& shape_regions,
                                     const WeightSolveOptions& options) {
  const Eigen::MatrixXd B = marker_basis(deformed, m.marker_vertices, m.regions, shape_regions);
  const ShapeRelations relations =
      resolve_shape_relations(deformed.description, deformed.shape_names);
  return solve_shape_weights(B, observed_marker_data(m, B, options, relations), options, relations);
}

DenseSource dense_source(const ProportionMatch& m, const Rig& target, const Rig& deformed) {
  if (m.source->kind != Animation::Kind::FullMesh)
    throw InputError(
        "residuals=dense needs a full-mesh source animation (this one has markers only)");
  const Mesh source_mesh = m.source_neutral
                               ? *m.source_neutral
                               : with_positions(target.neutral, m.source_points.neutral_mesh);
  if (!m.source_neutral && source_mesh.num_vertices() != target.num_vertices())
    throw InputError(
        "residuals=dense: the source has no neutral mesh and a different vertex "
        "count from the target, so no surface correspondence can be made");
  DenseSource out;
  out.correspondence = correspond_surfaces(deformed.neutral.V, target.neutral, source_mesh);
  out.source = m.source;
  out.neutral = m.source_points.neutral_mesh;
  return out;
}

Positions DenseSource::delta(int f) const {
  if (empty() || f < 0 || f >= num_frames())
    throw InputError("dense source: no frame " + std::to_string(f));
  Positions out(correspondence.size(), 3);
  correspondence.interpolate_difference(source->frames[static_cast<size_t>(f)], neutral,
                                        out.data());
  return out;
}

Eigen::MatrixXd DenseSource::deltas() const {
  Eigen::MatrixXd D(rows(), num_frames());
  tbb::parallel_for(0, num_frames(), [&](int f) {
    correspondence.interpolate_difference(source->frames[static_cast<size_t>(f)], neutral,
                                          D.col(f).data());
  });
  return D;
}

Eigen::MatrixXd DenseSource::project(const Eigen::MatrixXd& B) const {
  if (B.rows() != rows())
    throw InputError("dense source: a basis of " + std::to_string(B.rows()) + " rows for " +
                     std::to_string(rows()) + " (3 per target vertex)");
  const int F = num_frames();
  Eigen::MatrixXd C(B.cols(), F);
  // Blocks of frames interpolated into a per-thread buffer, used again (fresh memory costs a page
  // fault per 4 KB), then one matrix product each; the blocks depend on F only.
  constexpr int kBlock = 16;
  tbb::enumerable_thread_specific<Eigen::MatrixXd> buffers;
  tbb::parallel_for(0, (F + kBlock - 1) / kBlock, [&](int block) {
    const int first = block * kBlock, count = std::min(kBlock, F - first);
    Eigen::MatrixXd& D = buffers.local();
    if (D.size() == 0) {
      D.resize(rows(), kBlock);
      prepare_fresh_matrix(D);
    }
    for (int i = 0; i < count; ++i)
      correspondence.interpolate_difference(source->frames[static_cast<size_t>(first + i)], neutral,
                                            D.col(i).data());
    C.middleCols(first, count).noalias() = B.transpose() * D.leftCols(count);
  });
  return C;
}

Eigen::MatrixXd limit_to_marker_fit(const ProportionMatch& m, const Rig& deformed,
                                    const std::vector<std::vector<int>>& shape_regions,
                                    const WeightSolveOptions& options, const Eigen::MatrixXd& W,
                                    double marker_slack) {
  return limit_marker_error(marker_basis(deformed, m.marker_vertices, m.regions), m.D,
                            solve_marker_weights(m, deformed, shape_regions, options), W,
                            marker_slack);
}

Eigen::MatrixXd solve_dense_weights(const DenseSource& dense, const Rig& deformed,
                                    const WeightSolveOptions& options) {
  if (dense.rows() != 3 * static_cast<Eigen::Index>(deformed.num_vertices()))
    throw InputError("dense fit: the rig has " + std::to_string(deformed.num_vertices()) +
                     " vertices, the dense source " + std::to_string(dense.rows() / 3));
  if (options.robust_smoothing) {  // its noise estimate reads every row of D
    Eigen::MatrixXd B(dense.rows(), deformed.num_shapes());
    for (int k = 0; k < deformed.num_shapes(); ++k)
      B.col(k) = DenseNormalEquations::column(deformed.deltas[static_cast<size_t>(k)]);
    Eigen::MatrixXd D = dense.deltas();
    if (dense.vertex_weights.size() != 0) {
      check_vertex_weights(dense);
      // Rows scaled by √m_v: the least-squares problem of Σ_v m_v‖B_v w − D_v‖².
      const Eigen::VectorXd root = dense_row_weights(dense.vertex_weights, true);
      B = root.asDiagonal() * B;
      D = root.asDiagonal() * D;
    }
    return solve_all_frames(B, D, options, deformed);
  }
  DenseNormalEquations normal;
  normal.build(deformed, dense);
  return normal.solve(options, deformed);
}

Eigen::MatrixXd solve_dense_weights(const DenseSource& dense, const ProportionMatch& m,
                                    const Rig& deformed,
                                    const std::vector<std::vector<int>>& shape_regions,
                                    const WeightSolveOptions& options, double marker_slack) {
  return limit_to_marker_fit(m, deformed, shape_regions, options,
                             solve_dense_weights(dense, deformed, options), marker_slack);
}

Eigen::MatrixXd marker_residuals(const ProportionMatch& m, const Rig& deformed,
                                 const Eigen::MatrixXd& W) {
  Eigen::MatrixXd R = m.D - marker_basis(deformed, m.marker_vertices, m.regions) * W.transpose();
  const std::vector<std::vector<int>>& dropped = m.source_points.dropped;
  for (size_t f = 0; f < dropped.size(); ++f)
    for (int mk : dropped[f]) R.block(3 * mk, static_cast<Eigen::Index>(f), 3, 1).setZero();
  return R;
}

Eigen::MatrixXd held_out_marker_distances(const ProportionMatch& m, const Eigen::MatrixXd& B,
                                          const WeightSolveOptions& options,
                                          const ShapeRelations& relations, int folds) {
  const int M = m.markers.size(), F = m.num_frames();
  const std::vector<int> fold_of = marker_folds(M, m.regions.markers, folds);
  // Dropped markers (SourceMarkers::dropped) are filled from the other markers, and not measured
  // (distance 0 there; observed_marker_mask tells them apart).
  const Eigen::MatrixXd D = observed_marker_data(m, B, options, relations);
  const Eigen::MatrixXd observed = observed_marker_mask(m);
  Eigen::MatrixXd distances = Eigen::MatrixXd::Zero(M, F);  // per marker and frame
  for (int k = 0; k < folds; ++k) {
    std::vector<int> held_out;
    for (int mk = 0; mk < M; ++mk)
      if (fold_of[static_cast<size_t>(mk)] == k) held_out.push_back(mk);
    const Eigen::MatrixXd E =
        D - B * solve_without_markers(B, D, held_out, options, relations).transpose();
    for (int mk = 0; mk < M; ++mk)
      if (fold_of[static_cast<size_t>(mk)] == k)
        distances.row(mk) = E.middleRows(3 * mk, 3).colwise().norm().cwiseProduct(observed.row(mk));
  }
  return distances;
}

Eigen::MatrixXd held_out_marker_errors(const ProportionMatch& m, const Eigen::MatrixXd& B,
                                       const WeightSolveOptions& options,
                                       const ShapeRelations& relations, int folds) {
  const Eigen::MatrixXd squared =
      held_out_marker_distances(m, B, options, relations, folds).array().square().matrix();
  const Eigen::MatrixXd observed = observed_marker_mask(m);
  const int R = m.regions.size(), F = m.num_frames();
  Eigen::MatrixXd out(F, R + 1);
  for (int r = 0; r < R; ++r) {
    const std::vector<int>& region = m.regions.markers[static_cast<size_t>(r)];
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(F), count = Eigen::VectorXd::Zero(F);
    for (int mk : region) {
      sum += squared.row(mk).transpose();
      count += observed.row(mk).transpose();
    }
    out.col(r) = sum.cwiseQuotient(count.cwiseMax(1.0)).cwiseSqrt();
  }
  out.col(R) = squared.colwise()
                   .sum()
                   .transpose()
                   .cwiseQuotient(observed.colwise().sum().transpose().cwiseMax(1.0))
                   .cwiseSqrt();
  return out;
}

void attach_held_out_errors(std::vector<FrameReport>& frames, const ProportionMatch& m,
                            const Rig& deformed, int base_shapes,
                            const std::vector<std::vector<int>>& shape_regions,
                            const WeightSolveOptions& options) {
  if (static_cast<int>(frames.size()) != m.num_frames() || base_shapes > deformed.num_shapes() ||
      static_cast<int>(shape_regions.size()) != deformed.num_shapes())
    throw InputError("held-out errors: frame, shape or region counts do not match the rig");
  // The base rig's basis is the first base_shapes columns of the whole rig's.
  const Eigen::MatrixXd B = marker_basis(deformed, m.marker_vertices, m.regions, shape_regions);
  const std::vector<std::string> base_names(deformed.shape_names.begin(),
                                            deformed.shape_names.begin() + base_shapes);
  const Eigen::MatrixXd before =
      held_out_marker_errors(m, B.leftCols(base_shapes), options,
                             resolve_shape_relations(deformed.description, base_names));
  const Eigen::MatrixXd after =
      base_shapes == deformed.num_shapes()
          ? before
          : held_out_marker_errors(
                m, B, options, resolve_shape_relations(deformed.description, deformed.shape_names));
  const Eigen::Index R = m.regions.size();
  for (size_t f = 0; f < frames.size(); ++f) {
    const Eigen::Index row = static_cast<Eigen::Index>(f);
    frames[f].held_out_base = before(row, R);
    frames[f].held_out_final = after(row, R);
    frames[f].held_out_final_regions.clear();
    for (Eigen::Index r = 0; r < R; ++r)
      frames[f].held_out_final_regions.emplace_back(m.regions.names[static_cast<size_t>(r)],
                                                    after(row, r));
  }
}

Weights make_weights(const Rig& rig, const std::vector<int>& frame_numbers,
                     const Eigen::MatrixXd& W) {
  Weights out;
  out.shape_names = rig.shape_names;
  out.frame_numbers = frame_numbers;
  out.W = W;
  return out;
}

Supplement add_supplemental_shapes(const ProportionMatch& m, const Rig& target, const Rig& deformed,
                                   std::vector<std::vector<int>> shape_regions,
                                   const std::vector<RegionExpressionSpace>& spaces,
                                   const Eigen::MatrixXd& W_base, const RetargetOptions& options,
                                   const DenseSource* dense) {
  validate_retarget_options(options);
  RetargetOptions o = options;
  o.residuals = resolve_residual_mode(m, target, o.residuals);
  o.strategy = resolve_strategy(o.strategy, o.residuals);
  if (o.residuals == ResidualMode::Dense && !dense)
    throw InputError("residuals=dense: no dense source was given");
  const int F = m.num_frames();
  const int R = m.regions.size();
  if (static_cast<int>(spaces.size()) != R)
    throw InputError("expression spaces: " + std::to_string(spaces.size()) + " regions, the " +
                     "markers have " + std::to_string(R));
  if (W_base.rows() != F || W_base.cols() != deformed.num_shapes())
    throw InputError("base weights: " + std::to_string(W_base.rows()) + "×" +
                     std::to_string(W_base.cols()) + ", expected " + std::to_string(F) + "×" +
                     std::to_string(deformed.num_shapes()) + " (frames × shapes)");

  Supplement out{target, deformed, std::move(shape_regions), {}};
  Sculpting s{m,  o, dense, out, std::vector<std::optional<RegionSculptor>>(static_cast<size_t>(R)),
              {}, {}};
  // Mirror images first: every strategy then starts from the solve on the rig with them.
  Eigen::MatrixXd W_start = W_base;
  if (o.mirror_shapes && s.add_mirror_shapes()) W_start = s.solve();
  const Eigen::MatrixXd R_start = marker_residuals(m, out.deformed, W_start);
  auto region_rms = [&](const Eigen::MatrixXd& Rm, int f, int r) {
    return marker_error_stats(Rm.col(f), m.regions.markers[static_cast<size_t>(r)]).rms;
  };
  // Whether (f, r) with marker residuals Rm is worth a shape (see min_residual_fraction).
  auto needs_shape = [&](const Eigen::MatrixXd& Rm, int f, int r) {
    const double motion = region_rms(m.D, f, r);
    return region_rms(Rm, f, r) > std::max(o.residual_threshold, o.min_residual_fraction * motion);
  };
  // A problematic frame: also whether it leaves the target's range by enough
  // (min_excursion_fraction).
  auto flagged_needs_shape = [&](const ProblematicFrame& p, int r) {
    return relative_excursion(spaces[static_cast<size_t>(r)], p) > o.min_excursion_fraction &&
           needs_shape(R_start, p.frame, r);
  };
  switch (o.strategy) {
    case SupplementalStrategy::Auto:  // resolved above
    case SupplementalStrategy::None:
      break;
    case SupplementalStrategy::PerFrame:
      for (int r = 0; r < R; ++r)
        for (const ProblematicFrame& p : spaces[static_cast<size_t>(r)].problematic)
          if (flagged_needs_shape(p, r)) s.add_shape(W_start, R_start, p.frame, r);
      break;
    case SupplementalStrategy::Clustered:
      for (int r = 0; r < R; ++r) {
        std::set<int> candidates;
        for (const ProblematicFrame& p : spaces[static_cast<size_t>(r)].problematic)
          if (flagged_needs_shape(p, r)) candidates.insert(p.frame);
        if (o.residual_threshold > 0)
          for (int f = 0; f < F; ++f)
            if (needs_shape(R_start, f, r)) candidates.insert(f);
        const std::vector<int> rows = m.regions.rows(r);
        const std::vector<int> frames(candidates.begin(), candidates.end());
        Eigen::MatrixXd Rr(static_cast<Eigen::Index>(rows.size()),
                           static_cast<Eigen::Index>(frames.size()));
        for (size_t j = 0; j < frames.size(); ++j)
          for (size_t i = 0; i < rows.size(); ++i)
            Rr(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
                R_start(rows[i], frames[j]);
        for (int pick : cluster_representatives(Rr, o.max_new_shapes))
          s.add_shape(W_start, R_start, frames[static_cast<size_t>(pick)], r);
      }
      break;
    case SupplementalStrategy::Greedy: {
      if (o.residuals == ResidualMode::Markers && o.validate_shapes) {
        s.add_validated_greedy_shapes(W_start, needs_shape);
        break;
      }
      Eigen::MatrixXd W = W_start;
      Eigen::MatrixXd Rm = R_start;
      std::set<std::pair<int, int>> used;
      for (int n = 0; n < o.max_new_shapes; ++n) {
        double worst = -1;
        int wf = -1, wr = -1;
        for (int f = 0; f < F; ++f)
          for (int r = 0; r < R; ++r) {
            const double e = region_rms(Rm, f, r);
            if (e > worst && !used.count({f, r}) && needs_shape(Rm, f, r)) {
              worst = e;
              wf = f;
              wr = r;
            }
          }
        if (wf < 0) break;
        used.insert({wf, wr});
        s.add_shape(W, Rm, wf, wr);
        W = s.solve();
        Rm = marker_residuals(m, out.deformed, W);
      }
      break;
    }
  }
  return out;
}

TruthFrames resident_truth(const Animation& truth) {
  return {truth.num_frames(), [&truth](int f) { return truth.frames[static_cast<size_t>(f)]; }};
}

std::vector<FrameReport> frame_reports(const ProportionMatch& m,
                                       const std::vector<RegionExpressionSpace>& spaces,
                                       const Rig& target, const Eigen::MatrixXd& W_base,
                                       const Eigen::MatrixXd& R_base,
                                       const Eigen::MatrixXd& W_final,
                                       const Eigen::MatrixXd& R_final, const TruthFrames* truth) {
  const int F = m.num_frames();
  const auto mismatch = [&](const std::string& what) {
    return InputError("truth: " + what + ", expected " + std::to_string(F) + " of " +
                      std::to_string(target.num_vertices()));
  };
  if (truth && truth->num_frames != F)
    throw mismatch(std::to_string(truth->num_frames) + " frames");
  if (W_final.rows() != F || W_final.cols() != target.num_shapes() || W_base.rows() != F ||
      W_base.cols() > target.num_shapes())
    throw InputError("weights: " + std::to_string(W_final.rows()) + "×" +
                     std::to_string(W_final.cols()) + " for " + std::to_string(F) +
                     " frames and a rig of " + std::to_string(target.num_shapes()) + " shapes");
  std::vector<std::vector<std::string>> flagged(static_cast<size_t>(F));
  for (const RegionExpressionSpace& space : spaces)
    for (const ProblematicFrame& p : space.problematic)
      flagged[static_cast<size_t>(p.frame)].push_back(space.region);
  std::vector<FrameReport> frames(static_cast<size_t>(F));
  tbb::parallel_for(0, F, [&](int f) {  // frames are independent: the same on any thread count
    FrameReport& fr = frames[static_cast<size_t>(f)];
    fr.frame_number = m.frame_numbers()[static_cast<size_t>(f)];
    const std::vector<int> observed = observed_markers(m, f);
    fr.marker_base = marker_error_stats(R_base.col(f), observed);
    fr.marker_final = marker_error_stats(R_final.col(f), observed);
    fr.problematic_regions = flagged[static_cast<size_t>(f)];
    if (truth) {
      const Positions true_frame = truth->frame(f);
      if (true_frame.rows() != target.num_vertices())
        throw mismatch("frame " + std::to_string(fr.frame_number) + " has " +
                       std::to_string(true_frame.rows()) + " vertices");
      Eigen::VectorXd w = Eigen::VectorXd::Zero(target.num_shapes());
      w.head(W_base.cols()) = W_base.row(f).transpose();
      fr.surface_base = point_error_stats(target.evaluate(w) - true_frame);
      fr.surface_final =
          point_error_stats(target.evaluate(W_final.row(f).transpose()) - true_frame);
    }
  });
  return frames;
}

}  // namespace fg
