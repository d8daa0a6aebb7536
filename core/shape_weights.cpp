#include "core/shape_weights.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/bounded_lsq.hpp"
#include "core/error.hpp"
#include "core/exclusive_lsq.hpp"
#include "core/spacetime_lsq.hpp"

namespace fg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

void require_option(bool ok, const char* what) {
  if (!ok) throw InputError(std::string("weight solve: ") + what);
}

// The solve over the live shapes (#n): output weights u with bounds, gains folded in, symmetry
// as extra rows, per frame and then optionally in spacetime.
struct LiveProblem {
  MatrixXd B;                            // #rows'×#n (symmetry rows appended)
  MatrixXd D;                            // #rows'×#F
  VectorXd lower, upper, offset;         // #n
  std::vector<std::vector<int>> groups;  // exclusive groups over live indices
  Eigen::Index data_rows = 0;            // the rows of B before the symmetry rows
  BoundedLsqOptions bo;
};

// The strengths of the relations and smoothing terms (smoothing_hz is checked, and turned into
// smoothing, before).
void require_strengths(const WeightSolveOptions& o) {
  require_option(o.symmetry >= 0 && std::isfinite(o.symmetry), "symmetry must be >= 0");
  require_option(o.smoothing >= 0 && std::isfinite(o.smoothing), "smoothing must be >= 0");
  require_option(o.smoothing_first >= 0 && std::isfinite(o.smoothing_first),
                 "smoothing_first must be >= 0");
  require_option(o.max_branch_depth >= 0, "max_branch_depth must be >= 0");
}

// The shapes the solve moves: they move the rows, are active and have room between their limits.
struct LiveShapes {
  std::vector<int> live;   // #n shape indices, ascending
  std::vector<int> index;  // #K each shape's place in `live`, or -1
};

LiveShapes live_shapes(const MatrixXd& B, const ShapeRelations& relations) {
  const Eigen::Index K = B.cols();
  LiveShapes s;
  std::vector<int>& live = s.live;
  std::vector<int>& live_index = s.index;
  live_index.assign(static_cast<size_t>(K), -1);
  for (Eigen::Index k = 0; k < K; ++k)
    if (B.col(k).squaredNorm() > 0 && relations.active[static_cast<size_t>(k)] &&
        relations.lower[k] < relations.upper[k]) {
      live_index[static_cast<size_t>(k)] = static_cast<int>(live.size());
      live.push_back(static_cast<int>(k));
    }
  return s;
}

// The exclusive groups over live indices; a group with fewer than two live members is none.
std::vector<std::vector<int>> live_groups(const ShapeRelations& relations,
                                          const std::vector<int>& live_index) {
  std::vector<std::vector<int>> groups;
  for (const std::vector<int>& group : relations.exclusive) {
    std::vector<int> members;
    for (int k : group)
      if (live_index[static_cast<size_t>(k)] >= 0)
        members.push_back(live_index[static_cast<size_t>(k)]);
    if (members.size() >= 2) groups.push_back(std::move(members));
  }
  return groups;
}

// The symmetry pairs over live indices, those of weight 0 left out.
std::vector<ShapeRelations::Symmetry> live_pairs(const ShapeRelations& relations,
                                                 const std::vector<int>& live_index) {
  std::vector<ShapeRelations::Symmetry> pairs;
  for (const ShapeRelations::Symmetry& s : relations.symmetry) {
    const int a = live_index[static_cast<size_t>(s.left)],
              b = live_index[static_cast<size_t>(s.right)];
    if (a >= 0 && b >= 0 && s.weight > 0) pairs.push_back({a, b, s.weight});
  }
  return pairs;
}

// The rig description folded into p (whose B holds the live columns of B): gains, offsets and
// limits of the live shapes, the held shapes moved into the data, symmetry as extra rows.
void fold_relations(LiveProblem& p, const MatrixXd& B, const MatrixXd& D,
                    const ShapeRelations& relations, const VectorXd& rest,
                    const std::vector<int>& live,
                    const std::vector<ShapeRelations::Symmetry>& pairs, double symmetry,
                    double mean_diagonal) {
  const Eigen::Index n = static_cast<Eigen::Index>(live.size());
  // Gains folded in: B w = B diag(1/m) (u − offset). Held shapes move their part into the data,
  // at their fitted weight (rest − offset) / m.
  VectorXd held_fitted = (rest - relations.offset).cwiseQuotient(relations.multiplier);
  p.offset.resize(n);
  p.lower.resize(n);
  p.upper.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const int k = live[static_cast<size_t>(j)];
    p.B.col(j) /= relations.multiplier[k];
    p.offset[j] = relations.offset[k];
    p.lower[j] = relations.lower[k];
    p.upper[j] = relations.upper[k];
    held_fitted[k] = 0;  // solved, not held
  }
  p.bo.lower_bounds = p.lower;
  p.bo.upper_bounds = p.upper;
  const Eigen::Index rows = B.rows(), extra = static_cast<Eigen::Index>(pairs.size());
  p.data_rows = rows;
  p.D.resize(rows + extra, D.cols());
  p.D.topRows(rows) = D;
  p.D.topRows(rows).colwise() += p.B * p.offset - B * held_fitted;
  p.D.bottomRows(extra).setZero();
  if (extra > 0) {  // symmetry: rows √(s·weight)·(e_a − e_b), data 0
    p.B.conservativeResize(rows + extra, n);
    p.B.bottomRows(extra).setZero();
    for (Eigen::Index i = 0; i < extra; ++i) {
      const auto& s = pairs[static_cast<size_t>(i)];
      const double root = std::sqrt(symmetry * mean_diagonal * s.weight);
      p.B(rows + i, s.left) = root;
      p.B(rows + i, s.right) = -root;
    }
  }
}

// Frame-by-frame solve (exclusive search when groups are given). Chunks of 128 frames run in
// parallel, each warm-started in order (a temporal term chains the whole shot); the split depends
// on the frame count only.
MatrixXd solve_frames(const LiveProblem& p, const WeightSolveOptions& o, WeightSolveReport& rep) {
  const BoundedLsqSolver solver(p.B, p.bo);
  const Eigen::Index F = p.D.cols(), n = p.B.cols();
  MatrixXd W(n, F);
  const Eigen::Index chunk = p.bo.temporal > 0 ? std::max<Eigen::Index>(F, 1) : 128;
  const Eigen::Index chunks = (F + chunk - 1) / chunk;
  std::vector<WeightSolveReport> reports(static_cast<size_t>(chunks));
  const bool prior = p.bo.l2 > 0 && p.offset.any();
  ExclusiveOptions eo;
  eo.max_branch_depth = o.max_branch_depth;
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, chunks, 1), [&](const auto& range) {
    for (Eigen::Index c = range.begin(); c != range.end(); ++c) {
      const Eigen::Index first = c * chunk, count = std::min(chunk, F - first);
      const MatrixXd BtD = p.B.transpose() * p.D.middleCols(first, count);
      BoundedLsqState state;
      WeightSolveReport& r = reports[static_cast<size_t>(c)];
      for (Eigen::Index f = first; f < first + count; ++f) {
        const double norm = p.D.col(f).squaredNorm();
        const VectorXd bt_d = BtD.col(f - first);
        if (p.groups.empty()) {
          W.col(f) = solver.solve_projected(bt_d, norm, state, prior ? &p.offset : nullptr).w;
          continue;
        }
        const ExclusiveResult e = solve_exclusive_frame(solver, bt_d, norm, p.groups, state,
                                                        prior ? &p.offset : nullptr, eo);
        W.col(f) = e.result.w;
        r.relaxations += e.relaxations;
        if (!e.proven_optimal) {
          ++r.frames_not_proven;
          r.worst_gap_bound = std::max(r.worst_gap_bound, e.gap_bound);
        }
      }
    }
  });
  for (const WeightSolveReport& r : reports) {
    rep.relaxations += r.relaxations;
    rep.frames_not_proven += r.frames_not_proven;
    rep.worst_gap_bound = std::max(rep.worst_gap_bound, r.worst_gap_bound);
  }
  return W;
}

int count_violations(const MatrixXd& W, const std::vector<std::vector<int>>& groups) {
  int count = 0;
  for (Eigen::Index f = 0; f < W.cols(); ++f)
    count += static_cast<int>(violated_groups(W.col(f), groups).size());
  return count;
}

// Robust smoothing (iteratively reweighted least squares, Huber's penalty on the second
// differences): the quadratic penalty ½·s·H_kk·z² is the prior of a weight curvature z with
// standard deviation τ_k = σ / √(s·H_kk), σ the marker noise. Curvatures beyond 1.345·τ_k (Huber's
// constant for 95% efficiency under Gaussian noise) are events — a blink, a jaw snap — and are
// penalised linearly, so smoothing no longer flattens them. σ comes from the per-frame fit's
// residual. Returns the #n thresholds 1.345·τ_k, or empty when the rows cannot estimate σ.
VectorXd huber_scales(const LiveProblem& p, const WeightSolveOptions& o, const MatrixXd& W0) {
  const Eigen::Index rows = p.data_rows, n = p.B.cols(), F = p.D.cols();
  if (rows <= n || F < 3) return {};
  const auto B = p.B.topRows(rows);
  const double sigma2 = (B * W0 - p.D.topRows(rows)).squaredNorm() / double((rows - n) * F);
  const VectorXd curvature = B.colwise().squaredNorm().transpose();
  VectorXd threshold(n);
  for (Eigen::Index k = 0; k < n; ++k)
    threshold[k] = curvature[k] > 0 ? 1.345 * std::sqrt(sigma2 / (o.smoothing * curvature[k]))
                                    : std::numeric_limits<double>::infinity();
  return threshold;
}

// IRLS settles linearly; on the ICT capture 10 reweightings reach what 50 do to within 0.02 in
// the jitter ratio and 0.002 mm in full-face RMS (bench_spacetime).
constexpr int kMaxReweights = 10;

// One reweighting of the majorise-minimise iteration for Huber's penalty (each step lowers it):
// ω_kf = min(1, threshold_k / |Δ²w_kf|).
void reweight_events(const MatrixXd& W, const VectorXd& threshold, MatrixXd& omega) {
  const Eigen::Index n = W.rows(), F = W.cols();
  if (omega.size() == 0) omega.setOnes(n, F);
  for (Eigen::Index f = 1; f + 1 < F; ++f)
    for (Eigen::Index k = 0; k < n; ++k) {
      const double z = std::abs(W(k, f - 1) - 2 * W(k, f) + W(k, f + 1));
      omega(k, f) = z > threshold[k] ? threshold[k] / z : 1.0;
    }
}

// The whole shot as one problem, warm-started from the per-frame solution W0 (#n×#F), or from
// `start` (#n×#F) when given, with each exclusive group's losing members of W0 held at 0.
MatrixXd solve_smooth(const LiveProblem& p, const WeightSolveOptions& o, double scale,
                      const MatrixXd& W0, const MatrixXd* start, WeightSolveReport& rep) {
  const Eigen::Index F = p.D.cols(), n = p.B.cols();
  SpacetimeProblem sp;
  sp.H = p.B.transpose() * p.B;
  sp.H.diagonal().array() += p.bo.l2;
  sp.G = p.B.transpose() * p.D;
  if (p.bo.l2 > 0 && p.offset.any()) sp.G.colwise() += p.bo.l2 * p.offset;
  sp.constant = 0.5 * p.D.squaredNorm();
  // Each shape smoothed relative to its own curvature: one cutoff frequency for all of them
  // (a shape that barely moves the rows is not smoothed more than one that moves them a lot).
  sp.smoothing_scale = p.B.topRows(p.data_rows).colwise().squaredNorm().transpose() / scale;
  sp.lower = p.lower.replicate(1, F);
  sp.upper = p.upper.replicate(1, F);
  auto hold_losers = [&](const MatrixXd& W) {
    for (Eigen::Index f = 0; f < F; ++f)
      for (const std::vector<int>& group : p.groups) {
        int winner = -1;
        for (int k : group)
          if (W(k, f) > 0 && (winner < 0 || W(k, f) > W(winner, f))) winner = k;
        if (winner < 0) continue;
        for (int k : group)
          if (k != winner) sp.upper(k, f) = std::min(sp.upper(k, f), 0.0);
      }
  };
  hold_losers(W0);
  SpacetimeOptions so;
  so.second_difference = o.smoothing * scale;
  so.first_difference = o.smoothing_first * scale;
  so.tolerance = o.tolerance;
  const bool robust = o.robust_smoothing && o.lookahead < 0 && o.smoothing > 0;
  const VectorXd event_scale = robust ? huber_scales(p, o, W0) : VectorXd();
  SpacetimeResult r;
  MatrixXd warm = start ? *start : W0, previous;
  for (int holds = 0, reweights = 0;;) {
    warm = warm.cwiseMax(sp.lower).cwiseMin(sp.upper);
    r = o.lookahead < 0 ? solve_spacetime_lsq(sp, so, &warm)
                        : solve_spacetime_causal(sp, so, o.lookahead);
    rep.newton_iterations += r.iterations;
    ++rep.smooth_rounds;
    warm = r.W;
    // Groups the smooth solve activated twice keep their larger weight, and it runs again (each
    // round holds at least one more weight at 0; a few rounds in practice).
    if (!p.groups.empty() && count_violations(r.W, p.groups) > 0 && holds++ <= n) {
      hold_losers(r.W);
      continue;
    }
    if (event_scale.size() == 0 || reweights >= kMaxReweights) break;
    // IRLS settles linearly; it stops once no output weight moves by 1e-4 in a reweighting.
    if (reweights > 0 && (r.W - previous).lpNorm<Eigen::Infinity>() < 1e-4) break;
    previous = r.W;
    reweight_events(r.W, event_scale, sp.smoothing_weight);
    ++reweights;
    rep.robust_reweights = reweights;
  }
  rep.kkt_residual = r.kkt_residual;
  return r.W;
}

}  // namespace

double smoothing_for_cutoff(double hz, double fps) {
  // The second difference scales a component of angular frequency ω (radians per frame) by
  // (2·sin(ω/2))²; the penalty halves it where s₂·(2·sin(ω/2))⁴ = 1.
  const double x = 2 * std::sin(3.14159265358979323846 * hz / fps);
  return 1.0 / (x * x * x * x);
}

Eigen::MatrixXd solve_shape_weights(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                    const WeightSolveOptions& o, const ShapeRelations& relations,
                                    WeightSolveReport* report, const Eigen::MatrixXd* warm) {
  const Eigen::Index K = B.cols();
  if (relations.size() != K)
    throw InputError("weight solve: limits for " + std::to_string(relations.size()) +
                     " shapes, the basis has " + std::to_string(K));
  require_option(o.smoothing_hz >= 0 && std::isfinite(o.smoothing_hz), "smoothing_hz must be >= 0");
  if (o.smoothing_hz > 0) {
    if (!(o.fps > 0) || !(o.smoothing_hz < o.fps / 2))
      throw InputError("weight solve: smoothing_hz " + std::to_string(o.smoothing_hz) +
                       " must be below half the frame rate (" + std::to_string(o.fps) + " fps)");
    WeightSolveOptions by_strength = o;
    by_strength.smoothing += smoothing_for_cutoff(o.smoothing_hz, o.fps);
    by_strength.smoothing_hz = 0;
    return solve_shape_weights(B, D, by_strength, relations, report, warm);
  }
  require_strengths(o);
  WeightSolveReport local;
  WeightSolveReport& rep = report ? *report : local;
  rep = {};
  // A shape that cannot move the rows, or is inactive, rests at its gain offset (the output of
  // a zero fitted weight), inside its limits.
  const VectorXd rest = relations.offset.cwiseMax(relations.lower).cwiseMin(relations.upper);
  const LiveShapes shapes = live_shapes(B, relations);
  const std::vector<int>& live = shapes.live;
  MatrixXd W = rest.transpose().replicate(D.cols(), 1);
  if (live.empty()) return W;
  const Eigen::Index n = static_cast<Eigen::Index>(live.size());
  LiveProblem p;
  p.B.resize(B.rows(), n);
  for (Eigen::Index j = 0; j < n; ++j) p.B.col(j) = B.col(live[static_cast<size_t>(j)]);
  const double mean_diagonal = p.B.colwise().squaredNorm().mean();
  p.bo.l2 = o.l2 * mean_diagonal;
  p.bo.temporal = o.temporal * mean_diagonal;

  if (o.exclusive) p.groups = live_groups(relations, shapes.index);
  std::vector<ShapeRelations::Symmetry> pairs;
  if (o.symmetry > 0) pairs = live_pairs(relations, shapes.index);
  const bool smooth = o.smoothing > 0 || o.smoothing_first > 0;

  if (relations.default_limits() && p.groups.empty() && pairs.empty() && !smooth) {
    // The plain solve, bit for bit.
    const BoundedLsqSolver solver(p.B, p.bo);
    const BoundedLsqBatchResult batch = solve_bounded_lsq_batch(solver, D);
    for (Eigen::Index j = 0; j < n; ++j) W.col(live[static_cast<size_t>(j)]) = batch.W.col(j);
    return W;
  }

  fold_relations(p, B, D, relations, rest, live, pairs, o.symmetry, mean_diagonal);
  MatrixXd W_live = solve_frames(p, o, rep);
  if (smooth) {
    MatrixXd start;
    if (warm) {
      if (warm->rows() != D.cols() || warm->cols() != K)
        throw InputError("weight solve: a warm start of " + std::to_string(warm->rows()) + "×" +
                         std::to_string(warm->cols()) + " for " + std::to_string(D.cols()) +
                         " frames and " + std::to_string(K) + " shapes");
      start.resize(n, D.cols());
      for (Eigen::Index j = 0; j < n; ++j)
        start.row(j) = warm->col(live[static_cast<size_t>(j)]).transpose();
    }
    W_live = solve_smooth(p, o, mean_diagonal, W_live, warm ? &start : nullptr, rep);
  }
  if (!p.groups.empty()) rep.exclusive_violations = count_violations(W_live, p.groups);
  for (Eigen::Index j = 0; j < n; ++j)
    W.col(live[static_cast<size_t>(j)]) = W_live.row(j).transpose();
  return W;
}

}  // namespace fg
