#include "core/retarget.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>

#include "core/bounded_lsq.hpp"
#include "core/error.hpp"
#include "core/mesh_topology.hpp"
#include "core/rigid_fit.hpp"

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

Positions gather_rows(const Positions& P, const std::vector<int>& rows) {
  Positions out(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = P.row(rows[i]);
  return out;
}

// The source side at the markers: #M×3 per frame and for the neutral, in MarkerSet order.
struct SourceMarkers {
  std::vector<Positions> frames;
  Positions neutral;
  // Full-mesh sources only: the neutral mesh positions (#Vs×3), for dense residuals.
  Positions neutral_mesh;
};

SourceMarkers source_markers(const RetargetCase& c, const RetargetOptions& o) {
  const Animation& anim = c.source;
  const int F = anim.num_frames();
  if (F == 0) throw InputError("source: the animation has no frames");
  SourceMarkers out;
  std::vector<int> rows;
  if (anim.kind == Animation::Kind::FullMesh) {
    for (const Marker& m : c.markers.markers) {
      if (m.source_vertex < 0)
        throw InputError("markers.json: marker '" + m.name +
                         "' has no source_vertex, but the source is a full-mesh animation");
      if (m.source_vertex >= anim.points_per_frame())
        throw InputError("markers.json: marker '" + m.name + "' source_vertex " +
                         std::to_string(m.source_vertex) + " is out of range (the source has " +
                         std::to_string(anim.points_per_frame()) + " vertices)");
      rows.push_back(m.source_vertex);
    }
    if (c.source_neutral) {
      if (c.source_neutral->num_vertices() != anim.points_per_frame())
        throw InputError(
            "source/neutral.obj has " + std::to_string(c.source_neutral->num_vertices()) +
            " vertices but the source frames have " + std::to_string(anim.points_per_frame()));
      out.neutral_mesh = c.source_neutral->V;
    } else {
      if (o.neutral_frame < 0 || o.neutral_frame >= F)
        throw InputError("neutral_frame " + std::to_string(o.neutral_frame) +
                         " is out of range (the source has " + std::to_string(F) + " frames)");
      out.neutral_mesh = anim.frames[static_cast<size_t>(o.neutral_frame)];
    }
    out.neutral = gather_rows(out.neutral_mesh, rows);
    for (const Positions& frame : anim.frames) out.frames.push_back(gather_rows(frame, rows));
    return out;
  }

  for (const Marker& m : c.markers.markers) {
    const int row = anim.find_marker(m.source_marker);
    if (m.source_marker.empty() || row < 0)
      throw InputError("markers.json: marker '" + m.name + "' names source marker '" +
                       m.source_marker + "', which the source capture does not have");
    rows.push_back(row);
  }
  for (const Positions& frame : anim.frames) out.frames.push_back(gather_rows(frame, rows));
  if (o.neutral_markers) {
    if (o.neutral_markers->rows() != c.markers.size())
      throw InputError("neutral_markers has " + std::to_string(o.neutral_markers->rows()) +
                       " rows for " + std::to_string(c.markers.size()) + " markers");
    require_finite(*o.neutral_markers, "neutral_markers");
    out.neutral = *o.neutral_markers;
  } else {
    if (o.neutral_frame < 0 || o.neutral_frame >= F)
      throw InputError("neutral_frame " + std::to_string(o.neutral_frame) +
                       " is out of range (the source has " + std::to_string(F) + " frames)");
    out.neutral = out.frames[static_cast<size_t>(o.neutral_frame)];
  }
  if (!o.stable_markers.empty()) {
    std::vector<int> stable;
    for (const std::string& name : o.stable_markers) {
      int found = -1;
      for (int m = 0; m < c.markers.size(); ++m)
        if (c.markers.markers[static_cast<size_t>(m)].name == name) found = m;
      if (found < 0) throw InputError("stable_markers: no marker is named '" + name + "'");
      stable.push_back(found);
    }
    out.frames = remove_rigid_motion(out.frames, out.neutral, stable);
  }
  return out;
}

// Bounded solve of every frame: W #F×#K. Shapes whose column is zero (they move no marker of their
// regions) keep weight 0 and stay out of the solve.
Eigen::MatrixXd solve_all_frames(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                 const RetargetOptions& o) {
  std::vector<int> live;
  for (Eigen::Index k = 0; k < B.cols(); ++k)
    if (B.col(k).squaredNorm() > 0) live.push_back(static_cast<int>(k));
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(D.cols(), B.cols());
  if (live.empty()) return W;
  Eigen::MatrixXd B_live(B.rows(), static_cast<Eigen::Index>(live.size()));
  for (size_t j = 0; j < live.size(); ++j)
    B_live.col(static_cast<Eigen::Index>(j)) = B.col(live[j]);
  const double mean_diagonal = B_live.colwise().squaredNorm().mean();
  BoundedLsqOptions bo;
  bo.l2 = o.l2 * mean_diagonal;
  bo.temporal = o.temporal * mean_diagonal;
  const BoundedLsqSolver solver(B_live, bo);
  const BoundedLsqBatchResult batch = solve_bounded_lsq_batch(solver, D);
  for (size_t j = 0; j < live.size(); ++j)
    W.col(live[j]) = batch.W.col(static_cast<Eigen::Index>(j));
  return W;
}

Weights make_weights(const Rig& rig, const std::vector<int>& frame_numbers,
                     const Eigen::MatrixXd& W) {
  Weights out;
  out.shape_names = rig.shape_names;
  out.frame_numbers = frame_numbers;
  out.W = W;
  return out;
}

std::string frame_tag(int frame_number) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "f%04d", frame_number);
  return buf;
}

// Everything the supplemental stage needs, built once.
struct Context {
  const RetargetCase& c;
  const RetargetOptions& o;
  MarkerRegions regions;
  std::vector<int> marker_vertices;  // #M target vertex per marker
  SourceMarkers source;
  Eigen::MatrixXd D;  // #3M×#F
  TpsWarp warp, swapped;
  std::optional<SurfaceCorrespondence> correspondence;   // dense mode
  std::vector<std::optional<RegionSculptor>> sculptors;  // #R, built on first use
};

const RegionSculptor& sculptor_for(Context& ctx, const RetargetResult& res, int r) {
  auto& slot = ctx.sculptors[static_cast<size_t>(r)];
  if (slot) return *slot;
  const Mesh& rest = res.target.neutral;
  const std::vector<int> region_vertices = res.regions.vertices_of(r);
  std::vector<int> constrained;
  if (ctx.o.residuals == ResidualMode::Markers) {
    for (int m : ctx.regions.markers[static_cast<size_t>(r)])
      constrained.push_back(ctx.marker_vertices[static_cast<size_t>(m)]);
  } else {
    std::vector<char> inside(static_cast<size_t>(rest.num_vertices()), 0);
    for (int v : region_vertices) inside[static_cast<size_t>(v)] = 1;
    std::vector<int> outside;
    for (int v = 0; v < rest.num_vertices(); ++v)
      if (!inside[static_cast<size_t>(v)]) outside.push_back(v);
    const std::vector<int> hops =
        ring_distance(vertex_adjacency(rest), outside, ctx.o.dense_border_rings);
    for (int v : region_vertices)
      if (hops[static_cast<size_t>(v)] < 0) constrained.push_back(v);
    // The region's markers always carry their residual, even inside the border band.
    for (int m : ctx.regions.markers[static_cast<size_t>(r)]) {
      const int v = ctx.marker_vertices[static_cast<size_t>(m)];
      if (hops[static_cast<size_t>(v)] >= 0) constrained.push_back(v);
    }
    std::sort(constrained.begin(), constrained.end());
    constrained.erase(std::unique(constrained.begin(), constrained.end()), constrained.end());
  }
  if (constrained.empty())
    throw InputError("region '" + ctx.regions.names[static_cast<size_t>(r)] +
                     "' has no vertex to prescribe a residual on");
  slot.emplace(make_region_sculptor(rest, r, region_vertices, constrained, ctx.o.shell));
  return *slot;
}

// Adds one supplemental shape for frame f and region r from the weights W (#F×#K of res.deformed)
// whose marker residuals are R (#3M×#F).
void add_supplemental_shape(Context& ctx, RetargetResult& res, const Eigen::MatrixXd& W,
                            const Eigen::MatrixXd& R, int f, int r) {
  const RegionSculptor& sculptor = sculptor_for(ctx, res, r);
  Positions residual;
  if (ctx.o.residuals == ResidualMode::Markers) {
    residual = marker_rows(R.col(f), ctx.regions.markers[static_cast<size_t>(r)]);
  } else {
    Positions predicted = Positions::Zero(res.deformed.num_vertices(), 3);
    // W may predate shapes added since (per_frame and clustered build every shape from the base
    // solve): only its own columns take part.
    for (int k = 0; k < static_cast<int>(W.cols()); ++k)
      if (W(f, k) != 0.0) predicted += W(f, k) * res.deformed.deltas[static_cast<size_t>(k)];
    const Positions source_delta =
        ctx.c.source.frames[static_cast<size_t>(f)] - ctx.source.neutral_mesh;
    residual = dense_expression_residual(*ctx.correspondence, source_delta, predicted,
                                         sculptor.constrained);
  }
  const Positions delta = sculpt_supplemental_delta(sculptor, ctx.warp, ctx.swapped, residual);
  const Positions twin = warp_delta(ctx.warp, res.target.neutral.V, res.deformed.neutral.V, delta);

  const int frame_number = ctx.c.source.frame_numbers[static_cast<size_t>(f)];
  const std::string base_name = ctx.o.shape_prefix + "_" +
                                ctx.regions.names[static_cast<size_t>(r)] + "_" +
                                frame_tag(frame_number);
  std::string name = base_name;
  for (int n = 2; res.target.find_shape(name) >= 0; ++n) name = base_name + "_" + std::to_string(n);
  res.target.add_shape_delta(name, delta, "supplemental shape");
  res.deformed.add_shape_delta(name, twin, "supplemental shape");
  res.shape_regions.push_back({r});

  AddedShape added;
  added.name = name;
  added.region = ctx.regions.names[static_cast<size_t>(r)];
  added.frame = f;
  added.frame_number = frame_number;
  added.residual_rms =
      marker_error_stats(R.col(f), ctx.regions.markers[static_cast<size_t>(r)]).rms;
  res.added.push_back(added);
}

}  // namespace

ResidualMode parse_residual_mode(const std::string& text, const std::string& parameter) {
  if (text == "markers") return ResidualMode::Markers;
  if (text == "dense") return ResidualMode::Dense;
  throw InputError(parameter + ": '" + text + "' is not a residual mode (markers | dense)");
}

SupplementalStrategy parse_strategy(const std::string& text, const std::string& parameter) {
  if (text == "none") return SupplementalStrategy::None;
  if (text == "per_frame") return SupplementalStrategy::PerFrame;
  if (text == "greedy") return SupplementalStrategy::Greedy;
  if (text == "clustered") return SupplementalStrategy::Clustered;
  throw InputError(parameter + ": '" + text +
                   "' is not a strategy (none | per_frame | greedy | clustered)");
}

std::string to_string(ResidualMode mode) {
  return mode == ResidualMode::Markers ? "markers" : "dense";
}

std::string to_string(SupplementalStrategy strategy) {
  switch (strategy) {
    case SupplementalStrategy::None:
      return "none";
    case SupplementalStrategy::PerFrame:
      return "per_frame";
    case SupplementalStrategy::Greedy:
      return "greedy";
    case SupplementalStrategy::Clustered:
      return "clustered";
  }
  return "?";
}

Positions RetargetResult::target_frame(int f, bool final_weights) const {
  if (final_weights) return target.evaluate(weights.W.row(f).transpose());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(target.num_shapes());
  w.head(base_weights.num_shapes()) = base_weights.W.row(f).transpose();
  return target.evaluate(w);
}

RetargetResult retarget(const RetargetCase& c, const RetargetOptions& o) {
  if (o.max_new_shapes < 0) throw InputError("max_new_shapes must be ≥ 0");
  if (!(o.residual_threshold >= 0)) throw InputError("residual_threshold must be ≥ 0");
  if (!(o.min_residual_fraction >= 0)) throw InputError("min_residual_fraction must be ≥ 0");
  if (!(o.min_excursion_fraction >= 0)) throw InputError("min_excursion_fraction must be ≥ 0");
  if (o.dense_border_rings < 0) throw InputError("dense_border_rings must be ≥ 0");
  if (!(o.dense_marker_slack >= 0)) throw InputError("dense_marker_slack must be ≥ 0");
  if (!(o.l2 >= 0) || !(o.temporal >= 0)) throw InputError("l2 and temporal must be ≥ 0");
  c.target.validate("target");
  c.source.validate("source");
  c.markers.validate("markers.json", -1, c.target.num_vertices());
  if (c.target.num_shapes() == 0) throw InputError("target: the rig has no shapes");

  RetargetResult res;
  StageTimer timer(res.timings_ms);
  Context ctx{c, o, marker_regions(c.markers), c.markers.target_vertices(), {}, {}, {}, {}, {}, {}};
  ctx.source = source_markers(c, o);
  ctx.D = marker_delta_columns(ctx.source.frames, ctx.source.neutral);
  const int F = c.source.num_frames();
  const int R = ctx.regions.size();
  if (o.residuals == ResidualMode::Dense && c.source.kind != Animation::Kind::FullMesh)
    throw InputError(
        "residuals=dense needs a full-mesh source animation (this one has markers only)");
  timer.lap("source_markers");

  // 1. Proportion matching.
  const Positions target_markers = gather_rows(c.target.neutral.V, ctx.marker_vertices);
  ctx.warp = fit_tps(target_markers, ctx.source.neutral, o.tps);
  ctx.swapped = fit_swapped_tps(ctx.warp);
  res.warp = ctx.warp;
  res.target = c.target;
  res.deformed = warp_rig(ctx.warp, c.target);
  res.regions = target_vertex_regions(c.target, c.markers, ctx.regions);
  res.target.regions = res.regions;
  res.deformed.regions = res.regions;
  timer.lap("tps_match");

  // 2. Expression spaces per region.
  ExpressionSpaceOptions eo;
  eo.variance_kept = o.variance_kept;
  const Eigen::MatrixXd source_rows = ctx.D.transpose();  // #F×3M
  std::vector<std::vector<int>> flagged(static_cast<size_t>(F));
  for (int r = 0; r < R; ++r) {
    const std::vector<int>& ms = ctx.regions.markers[static_cast<size_t>(r)];
    std::vector<int> vertices, cols;
    for (int m : ms) vertices.push_back(ctx.marker_vertices[static_cast<size_t>(m)]);
    for (int col : ctx.regions.rows(r)) cols.push_back(col);
    Eigen::MatrixXd region_source(F, static_cast<Eigen::Index>(cols.size()));
    for (size_t j = 0; j < cols.size(); ++j)
      region_source.col(static_cast<Eigen::Index>(j)) = source_rows.col(cols[j]);
    RegionExpressionSpace space =
        compare_expression_space(shape_marker_deltas(res.deformed, vertices), region_source, eo);
    space.region = ctx.regions.names[static_cast<size_t>(r)];
    space.markers = ms;
    for (const ProblematicFrame& p : space.problematic)
      flagged[static_cast<size_t>(p.frame)].push_back(r);
    res.spaces.push_back(std::move(space));
  }
  timer.lap("pca_compare");

  // 3. Base solve.
  res.shape_regions = assign_shapes_to_regions(res.deformed, ctx.marker_vertices, ctx.regions,
                                               o.shared_region_fraction);
  auto solve = [&]() {
    return solve_all_frames(
        marker_basis(res.deformed, ctx.marker_vertices, ctx.regions, res.shape_regions), ctx.D, o);
  };
  auto residuals = [&](const Eigen::MatrixXd& W) -> Eigen::MatrixXd {
    return ctx.D - marker_basis(res.deformed, ctx.marker_vertices, ctx.regions) * W.transpose();
  };
  const Eigen::MatrixXd W_base = solve();
  const Eigen::MatrixXd R_base = residuals(W_base);
  res.base_weights = make_weights(c.target, c.source.frame_numbers, W_base);
  timer.lap("base_solve");

  // 4. Supplemental shapes.
  ctx.sculptors.resize(static_cast<size_t>(R));
  if (o.residuals == ResidualMode::Dense) {
    const Mesh source_mesh = c.source_neutral
                                 ? *c.source_neutral
                                 : with_positions(c.target.neutral, ctx.source.neutral_mesh);
    if (!c.source_neutral && source_mesh.num_vertices() != c.target.num_vertices())
      throw InputError(
          "residuals=dense: the source has no neutral mesh and a different vertex "
          "count from the target, so no surface correspondence can be made");
    ctx.correspondence = correspond_surfaces(res.deformed.neutral.V, c.target.neutral, source_mesh);
  }
  // Dense fit: every target vertex against the source's expression delta at its corresponding
  // point, both in deformed (source) space; xyz interleaved per vertex, #3Vt rows.
  const bool dense_fit = o.residuals == ResidualMode::Dense && o.dense_fit;
  Eigen::MatrixXd D_dense;
  if (dense_fit) {
    const Eigen::Index rows = 3 * static_cast<Eigen::Index>(c.target.num_vertices());
    D_dense.resize(rows, F);
    for (int f = 0; f < F; ++f) {
      const Positions sampled = ctx.correspondence->interpolate(
          c.source.frames[static_cast<size_t>(f)] - ctx.source.neutral_mesh);
      D_dense.col(f) = Eigen::Map<const Eigen::VectorXd>(sampled.data(), rows);
    }
  }
  auto solve_after_base = [&]() -> Eigen::MatrixXd {
    if (!dense_fit) return solve();
    const Eigen::Index rows = D_dense.rows();
    Eigen::MatrixXd B(rows, res.deformed.num_shapes());
    for (int k = 0; k < res.deformed.num_shapes(); ++k)
      B.col(k) = Eigen::Map<const Eigen::VectorXd>(
          res.deformed.deltas[static_cast<size_t>(k)].data(), rows);
    return limit_marker_error(marker_basis(res.deformed, ctx.marker_vertices, ctx.regions), ctx.D,
                              solve(), solve_all_frames(B, D_dense, o), o.dense_marker_slack);
  };
  auto region_rms = [&](const Eigen::MatrixXd& Rm, int f, int r) {
    return marker_error_stats(Rm.col(f), ctx.regions.markers[static_cast<size_t>(r)]).rms;
  };
  // Whether (f, r) with marker residuals Rm is worth a shape (see min_residual_fraction).
  auto needs_shape = [&](const Eigen::MatrixXd& Rm, int f, int r) {
    const double motion = region_rms(ctx.D, f, r);
    return region_rms(Rm, f, r) > std::max(o.residual_threshold, o.min_residual_fraction * motion);
  };
  // A problematic frame: also whether it leaves the target's range by enough
  // (min_excursion_fraction).
  auto flagged_needs_shape = [&](const ProblematicFrame& p, int r) {
    return relative_excursion(res.spaces[static_cast<size_t>(r)], p) > o.min_excursion_fraction &&
           needs_shape(R_base, p.frame, r);
  };
  Eigen::MatrixXd W = W_base;
  switch (o.strategy) {
    case SupplementalStrategy::None:
      break;
    case SupplementalStrategy::PerFrame:
      for (int r = 0; r < R; ++r)
        for (const ProblematicFrame& p : res.spaces[static_cast<size_t>(r)].problematic)
          if (flagged_needs_shape(p, r))
            add_supplemental_shape(ctx, res, W_base, R_base, p.frame, r);
      break;
    case SupplementalStrategy::Clustered:
      for (int r = 0; r < R; ++r) {
        std::set<int> candidates;
        for (const ProblematicFrame& p : res.spaces[static_cast<size_t>(r)].problematic)
          if (flagged_needs_shape(p, r)) candidates.insert(p.frame);
        if (o.residual_threshold > 0)
          for (int f = 0; f < F; ++f)
            if (needs_shape(R_base, f, r)) candidates.insert(f);
        const std::vector<int> rows = ctx.regions.rows(r);
        const std::vector<int> frames(candidates.begin(), candidates.end());
        Eigen::MatrixXd Rr(static_cast<Eigen::Index>(rows.size()),
                           static_cast<Eigen::Index>(frames.size()));
        for (size_t j = 0; j < frames.size(); ++j)
          for (size_t i = 0; i < rows.size(); ++i)
            Rr(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
                R_base(rows[i], frames[j]);
        for (int pick : cluster_representatives(Rr, o.max_new_shapes))
          add_supplemental_shape(ctx, res, W_base, R_base, frames[static_cast<size_t>(pick)], r);
      }
      break;
    case SupplementalStrategy::Greedy: {
      Eigen::MatrixXd Rm = R_base;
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
        add_supplemental_shape(ctx, res, W, Rm, wf, wr);
        W = solve_after_base();
        Rm = residuals(W);
      }
      break;
    }
  }
  timer.lap("supplemental");

  // 5. Final solve and report.
  const bool resolved = o.strategy == SupplementalStrategy::Greedy && !res.added.empty();
  if (!resolved && (!res.added.empty() || dense_fit)) W = solve_after_base();
  const Eigen::MatrixXd R_final = (res.added.empty() && !dense_fit) ? R_base : residuals(W);
  res.weights = make_weights(res.target, c.source.frame_numbers, W);
  timer.lap("final_solve");

  res.has_truth = c.truth.has_value();
  if (res.has_truth) {
    if (c.truth->num_frames() != F || c.truth->points_per_frame() != c.target.num_vertices())
      throw InputError("truth: " + std::to_string(c.truth->num_frames()) + " frames of " +
                       std::to_string(c.truth->points_per_frame()) + " vertices, expected " +
                       std::to_string(F) + " of " + std::to_string(c.target.num_vertices()));
  }
  res.frames.resize(static_cast<size_t>(F));
  for (int f = 0; f < F; ++f) {
    FrameReport& fr = res.frames[static_cast<size_t>(f)];
    fr.frame_number = c.source.frame_numbers[static_cast<size_t>(f)];
    fr.marker_base = marker_error_stats(R_base.col(f));
    fr.marker_final = marker_error_stats(R_final.col(f));
    for (int r : flagged[static_cast<size_t>(f)])
      fr.problematic_regions.push_back(ctx.regions.names[static_cast<size_t>(r)]);
    if (res.has_truth) {
      const Positions& truth = c.truth->frames[static_cast<size_t>(f)];
      fr.surface_base = point_error_stats(res.target_frame(f, false) - truth);
      fr.surface_final = point_error_stats(res.target_frame(f, true) - truth);
    }
  }
  timer.lap("report");
  return res;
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
