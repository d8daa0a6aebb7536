// The weight solve of issue 14 against an Audio2Face-style baseline, on marker-only captures
// built from the ICT data (tests/support/ict_case.hpp), and its speed.
//
// Capture: the ICT target person with all 53 expressions (the oracle rig of the ICT case) driven
// by the real 180-frame ARKit performance at 60 fps; the 68 landmarks as markers, with rigid head
// motion (±8°, ±1 cm), 0.5 mm Gaussian noise per coordinate and a separate noisy neutral capture;
// the head motion is removed by a rigid fit to the nose bridge and eye corners. Every solve uses
// the same rig, so the truth weights and the true surface are known.
//
// Rows:
//   per-frame BVLS             today's NNLS Solve (l2 1e-6)
//   A2F-style                  per-frame BVLS, previous-frame pull (temporal 1), cancel pairs by
//                              two passes (zero the weaker, re-solve), multipliers after the solve
//   spacetime (ours)           exact exclusive pairs, symmetry, second-difference smoothing at a
//                              cutoff frequency, one bounded problem for the shot
//   auto cutoff                the cutoff chosen per shot by markers held out of the solve
//                              (core/smoothing_cutoff.hpp, RetargetOptions::smoothing_hz auto)
//   causal (ours, L frames)    the same in live mode, latency L frames
//   expression-aware head fit  the stable markers fitted onto where the rig's expression puts
//                              them, not onto the neutral (core/head_stabilisation.hpp)
//   1 s neutral take           the neutral capture as 60 frames (the head swaying), aligned and
//                              averaged (neutral_capture_markers) instead of one noisy frame
//   robust spacetime           Huber's penalty on the second differences (iteratively
//                              reweighted), its scale from the marker noise: events keep their
//                              curvature (WeightSolveOptions::robust_smoothing)
// Columns: exclusive-pair violations (frame × pair), weights out of [0, 1] after gains, surface
// jitter (mean RMS of the second time difference) relative to the truth's, full-face RMS (cm),
// blink peaks (eyeBlink maxima of the truth above 0.5, worst relative error), time per frame.
//
//   bench_spacetime                          the table (3 noise seeds), then the timings
//   bench_spacetime --benchmark_filter=NONE  the table only
//   bench_spacetime --no-table               the timings only
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench/ict_capture.hpp"
#include "core/bounded_lsq.hpp"
#include "core/exclusive_lsq.hpp"
#include "core/head_stabilisation.hpp"
#include "core/retarget_stages.hpp"
#include "core/rig_description.hpp"
#include "core/rigid_fit.hpp"
#include "core/shape_weights.hpp"
#include "core/smoothing_cutoff.hpp"
#include "core/spacetime_lsq.hpp"
#include "tests/support/ict_case.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Capture {
  fg::Rig rig;                       // 53 shapes
  std::vector<int> landmarks;        // #M target vertices
  MatrixXd W_true;                   // #F×#K
  std::vector<fg::Positions> truth;  // #F full-face frames
  MatrixXd B;                        // #3M×#K shape deltas at the markers
  MatrixXd D;                        // #3M×#F marker deltas after head-motion removal
  MatrixXd D_expression;             // the same, head motion removed with the expression
                                     // (core/head_stabilisation.hpp, the solve's rig)
  MatrixXd D_take;                   // D_expression against a 1 s neutral take (60 noisy frames,
                                     // the head swaying), aligned and averaged as TPS Match does
  double fps = 60;
};

fg::Positions gather(const fg::Positions& P, const std::vector<int>& rows) {
  fg::Positions out(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = P.row(rows[i]);
  return out;
}

VectorXd interleave(const fg::Positions& P) {
  VectorXd v(3 * P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i) v.segment<3>(3 * i) = P.row(i).transpose();
  return v;
}

const fg::testing::IctCase& ict() {
  static const fg::testing::IctCase c = fg::testing::make_ict_case();
  return c;
}

Capture make_capture(unsigned seed, double noise_cm) {
  const fg::testing::IctCase& c = ict();
  Capture cap;
  cap.rig = c.oracle_target;
  cap.W_true = c.weights;
  cap.truth = c.c.truth->frames;
  cap.fps = c.c.source.fps;
  for (const fg::Marker& m : c.c.markers.markers) cap.landmarks.push_back(m.target_vertex);
  const Eigen::Index M = static_cast<Eigen::Index>(cap.landmarks.size());
  cap.B.resize(3 * M, cap.rig.num_shapes());
  for (int k = 0; k < cap.rig.num_shapes(); ++k)
    cap.B.col(k) = interleave(gather(cap.rig.deltas[static_cast<size_t>(k)], cap.landmarks));

  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, noise_cm);
  auto noisy = [&](fg::Positions P) {
    for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] += normal(rng);
    return P;
  };
  const fg::Positions neutral = gather(cap.rig.neutral.V, cap.landmarks);
  const Eigen::RowVector3d centre = neutral.colwise().mean();
  const fg::Positions neutral_capture = noisy(neutral);
  std::vector<fg::Positions> frames;
  const double deg = 3.14159265358979 / 180;
  for (size_t f = 0; f < cap.truth.size(); ++f) {
    const double t = static_cast<double>(f) / cap.fps;
    fg::RigidTransform head;
    head.rotation = (Eigen::AngleAxisd(8 * deg * std::sin(2.1 * t), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(5 * deg * std::sin(3.3 * t + 1), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    head.translation = Eigen::RowVector3d(std::sin(1.7 * t), 0.6 * std::sin(2.9 * t + 2),
                                          0.4 * std::cos(1.3 * t)) +
                       centre - centre * head.rotation.transpose();
    frames.push_back(noisy(head.apply(gather(cap.truth[f], cap.landmarks))));
  }
  // Nose bridge (27–30) and eye corners (36, 39, 42, 45): the stable markers.
  const std::vector<int> stable = {27, 28, 29, 30, 36, 39, 42, 45};
  auto deltas = [&](const std::vector<fg::Positions>& steady, const fg::Positions& rest) {
    MatrixXd D(3 * M, static_cast<Eigen::Index>(steady.size()));
    for (size_t f = 0; f < steady.size(); ++f)
      D.col(static_cast<Eigen::Index>(f)) = interleave(steady[f] - rest);
    return D;
  };
  // Head motion removed with the expression, against the neutral `rest`.
  const fg::ShapeRelations relations =
      fg::resolve_shape_relations(cap.rig.description, cap.rig.shape_names);
  auto expression_deltas = [&](const fg::Positions& rest) {
    return deltas(
        fg::stabilise_with_expression(frames, rest, stable, {}, cap.B, relations, {}).frames, rest);
  };
  cap.D = deltas(fg::remove_rigid_motion(frames, neutral_capture, stable), neutral_capture);
  cap.D_expression = expression_deltas(neutral_capture);
  // The neutral as a take: frame 0 the single capture above, 59 more with the head swaying.
  fg::Animation take;
  take.kind = fg::Animation::Kind::MarkersOnly;
  fg::MarkerSet set;
  for (Eigen::Index m = 0; m < M; ++m) {
    take.marker_names.push_back("m" + std::to_string(m));
    set.markers.push_back({"m" + std::to_string(m), -1, take.marker_names.back(), 0, "all"});
  }
  for (int f = 0; f < 60; ++f) {
    fg::RigidTransform sway;
    sway.rotation =
        Eigen::AngleAxisd(f ? 2 * deg * std::sin(0.2 * f) : 0.0, Eigen::Vector3d::UnitY())
            .toRotationMatrix();
    sway.translation = centre - centre * sway.rotation.transpose() +
                       Eigen::RowVector3d(f ? 0.1 * std::sin(0.3 * f) : 0.0, 0, 0);
    take.frames.push_back(f ? noisy(sway.apply(neutral)) : neutral_capture);
    take.frame_numbers.push_back(f);
  }
  cap.D_take = expression_deltas(fg::neutral_capture_markers(take, set, "neutral take"));
  return cap;
}

fg::ShapeRelations ict_relations(const fg::Rig& rig) {
  return fg::resolve_shape_relations(rig.description, rig.shape_names);
}

// A2F-style: per-frame BVLS with a previous-frame pull; a cancel pair with both weights > 0 is
// handled by a second solve with the weaker one held at 0; gains applied after the solve.
MatrixXd a2f_baseline(const MatrixXd& B, const MatrixXd& D, const fg::ShapeRelations& rel,
                      double temporal, const VectorXd& multiplier) {
  const double mean_diagonal = B.colwise().squaredNorm().mean();
  fg::BoundedLsqOptions o;
  o.l2 = 1e-6 * mean_diagonal;
  o.temporal = temporal * mean_diagonal;
  const fg::BoundedLsqSolver solver(B, o);
  MatrixXd W(D.cols(), B.cols());
  fg::BoundedLsqState state;
  for (Eigen::Index f = 0; f < D.cols(); ++f) {
    const VectorXd bt_d = B.transpose() * D.col(f);
    fg::BoundedLsqState start = state;
    fg::BoundedLsqResult r = solver.solve_projected(bt_d, D.col(f).squaredNorm(), state);
    VectorXd upper = solver.upper();
    bool again = false;
    for (const std::vector<int>& pair : rel.exclusive) {
      if (pair.size() != 2 || !(r.w[pair[0]] > 0 && r.w[pair[1]] > 0)) continue;
      upper[r.w[pair[0]] < r.w[pair[1]] ? pair[0] : pair[1]] = 0.0;
      again = true;
    }
    if (again) {
      state = start;
      r = solver.solve_projected_within(bt_d, D.col(f).squaredNorm(), state, nullptr, nullptr,
                                        &upper);
    }
    W.row(f) = r.w.cwiseProduct(multiplier).transpose();
  }
  return W;
}

struct Row {
  std::string label;
  MatrixXd W;  // #F×#K
  double seconds = 0;
  fg::WeightSolveReport report;
};

struct Metrics {
  int violations = 0, out_of_range = 0;
  double jitter_ratio = 0, rms = 0, blink_error = 0;
};

double mean_second_difference_rms(const std::vector<fg::Positions>& P) {
  double sum = 0;
  for (size_t f = 1; f + 1 < P.size(); ++f)
    sum += std::sqrt((P[f - 1] - 2 * P[f] + P[f + 1]).rowwise().squaredNorm().mean());
  return sum / static_cast<double>(P.size() - 2);
}

Metrics measure(const Capture& cap, const fg::ShapeRelations& rel, const MatrixXd& W) {
  Metrics m;
  std::vector<fg::Positions> surface;
  double rms = 0;
  for (Eigen::Index f = 0; f < W.rows(); ++f) {
    surface.push_back(cap.rig.evaluate(W.row(f).transpose()));
    rms += std::sqrt(
        (surface.back() - cap.truth[static_cast<size_t>(f)]).rowwise().squaredNorm().mean());
    for (const std::vector<int>& g : rel.exclusive)
      m.violations += static_cast<int>(fg::violated_groups(W.row(f).transpose(), {g}).size());
  }
  m.out_of_range = static_cast<int>(((W.array() < 0) || (W.array() > 1)).count());
  m.rms = rms / static_cast<double>(W.rows());
  m.jitter_ratio = mean_second_difference_rms(surface) / mean_second_difference_rms(cap.truth);
  // Blink peaks: local maxima of the true eyeBlink weights above 0.5, against the solve's
  // maximum within ±2 frames.
  for (const char* name : {"eyeBlink_L", "eyeBlink_R"}) {
    const int k = cap.rig.find_shape(name);
    const VectorXd truth = cap.W_true.col(k);
    for (Eigen::Index f = 1; f + 1 < truth.size(); ++f) {
      if (!(truth[f] > 0.5 && truth[f] >= truth[f - 1] && truth[f] > truth[f + 1])) continue;
      const Eigen::Index a = std::max<Eigen::Index>(0, f - 2);
      const Eigen::Index n = std::min<Eigen::Index>(truth.size(), f + 3) - a;
      const double peak = W.col(k).segment(a, n).maxCoeff();
      m.blink_error = std::max(m.blink_error, std::abs(peak / truth[f] - 1));
    }
  }
  return m;
}

// The truth's eyeBlink peaks that `measure` checks (local maxima above 0.5), both eyes.
VectorXd true_blink_peaks(const Capture& cap) {
  std::vector<double> peaks;
  for (const char* name : {"eyeBlink_L", "eyeBlink_R"}) {
    const VectorXd truth = cap.W_true.col(cap.rig.find_shape(name));
    for (Eigen::Index f = 1; f + 1 < truth.size(); ++f)
      if (truth[f] > 0.5 && truth[f] >= truth[f - 1] && truth[f] > truth[f + 1])
        peaks.push_back(truth[f]);
  }
  return Eigen::Map<const VectorXd>(peaks.data(), static_cast<Eigen::Index>(peaks.size()));
}

// What the markers can say about a blink: the standard deviation of eyeBlink's least-squares
// weight in one frame at this noise (B #3M×#K, the complete rig; no bounds, no prior), the
// smallest of any unbiased per-frame estimate (Cramér–Rao, Gaussian noise). Within 5% at every
// peak of every seed asks for about 2.5σ ≤ 5% of the peak, which a smoothed estimate reaches by
// averaging about (σ/σ_needed)² frames of the same weight.
void print_blink_information(const MatrixXd& B, int k, double noise_cm, const VectorXd& peaks) {
  if (B.size() == 0 || peaks.size() == 0) return;
  MatrixXd G = B.transpose() * B;
  G.diagonal().array() += 1e-6 * G.diagonal().mean();
  const MatrixXd covariance = G.inverse();
  const double sigma = noise_cm * std::sqrt(covariance(k, k));
  const double needed = 0.05 * peaks.minCoeff() / 2.5;
  std::printf(
      "eyeBlink_L from the markers alone at %.1f mm noise: σ = %.3f per frame (least squares, "
      "complete rig); its %ld blink peaks (%.2f–%.2f) within 5%% need σ ≤ %.3f, about %.0f "
      "frames of averaging per peak\n\n",
      10 * noise_cm, sigma, static_cast<long>(peaks.size()), peaks.minCoeff(), peaks.maxCoeff(),
      needed, (sigma / needed) * (sigma / needed));
}

template <class F>
Row timed(const std::string& label, const F& solve) {
  const auto start = std::chrono::steady_clock::now();
  Row r;
  r.label = label;
  r.W = solve(r.report);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// The smoothing strength for a cutoff frequency: the second-difference filter halves a component
// of frequency ν where s₂·(2πν/fps)⁴ equals the data term's (relative) curvature 1.
double smoothing_for_cutoff(double hz, double fps) {
  const double x = 2 * 3.14159265358979 * hz / fps;
  return 1.0 / (x * x * x * x);
}

int g_seeds = 3;  // --seeds=N

void print_table() {
  if (!fg::testing::ict_data_available()) {
    std::printf("spacetime table: ../shared/data is absent, skipped\n");
    return;
  }
  std::printf(
      "\nICT marker-only capture, 68 markers, 180 frames at 60 fps, head motion, 0.5 mm "
      "noise; mean of %d noise seeds (worst for violations and blink error)\n\n",
      g_seeds);
  std::printf(
      "| solve | pair violations | weights out of [0,1] | jitter / truth | full-face RMS (mm) | "
      "worst blink peak error | time / frame | KKT | Newton steps (rounds) |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> labels;
  std::vector<Metrics> sums;
  std::vector<double> times;
  std::vector<fg::WeightSolveReport> reports;
  std::map<std::string, std::string> chosen_cutoffs;  // auto rows: the cutoff of each seed
  MatrixXd B;            // the capture's basis (the same for every seed)
  int blink = -1;        // eyeBlink_L's column
  VectorXd blink_peaks;  // the truth's eyeBlink peaks (those `measure` checks)
  for (unsigned seed = 1; seed <= static_cast<unsigned>(g_seeds); ++seed) {
    const Capture cap = make_capture(seed, 0.05);
    if (seed == 1) {
      B = cap.B;
      blink = cap.rig.find_shape("eyeBlink_L");
      blink_peaks = true_blink_peaks(cap);
    }
    const fg::ShapeRelations rel = ict_relations(cap.rig);
    const Eigen::Index K = cap.B.cols();
    const VectorXd unit = VectorXd::Ones(K);
    std::vector<Row> rows;
    rows.push_back(timed("per-frame BVLS (today)", [&](fg::WeightSolveReport& rep) {
      return fg::solve_shape_weights(cap.B, cap.D, {}, rel, &rep);
    }));
    rows.push_back(timed("per-frame BVLS, temporal 1 (today)", [&](fg::WeightSolveReport& rep) {
      return fg::solve_shape_weights(cap.B, cap.D, {1e-6, 1.0}, rel, &rep);
    }));
    rows.push_back(timed("A2F-style (pull 1, two-pass cancel)", [&](fg::WeightSolveReport&) {
      return a2f_baseline(cap.B, cap.D, rel, 1.0, unit);
    }));
    // Our spacetime solve at a cutoff: exclusive pairs, symmetry 0.01.
    auto spacetime = [&](double hz) {
      fg::WeightSolveOptions o;
      o.exclusive = true;
      o.symmetry = 0.01;
      o.smoothing = smoothing_for_cutoff(hz, cap.fps);
      return o;
    };
    auto spacetime_row = [&](const char* format, double hz, const MatrixXd& D) {
      char label[96];
      std::snprintf(label, sizeof label, format, hz);
      const fg::WeightSolveOptions o = spacetime(hz);
      rows.push_back(timed(label, [&](fg::WeightSolveReport& rep) {
        return fg::solve_shape_weights(cap.B, D, o, rel, &rep);
      }));
    };
    // The relations one at a time: the symmetry pull toward the other eye is what holds a
    // one-eyed closure down (the capture winks).
    for (int relations = 0; relations < 2; ++relations) {
      fg::WeightSolveOptions o = spacetime(6.0);
      o.exclusive = relations == 1;
      o.symmetry = 0.0;
      rows.push_back(timed(relations ? "spacetime 6 Hz, exclusive, no symmetry (ours)"
                                     : "spacetime 6 Hz, no relations (ours)",
                           [&](fg::WeightSolveReport& rep) {
                             return fg::solve_shape_weights(cap.B, cap.D, o, rel, &rep);
                           }));
    }
    for (double hz : {4.0, 6.0, 8.0}) {
      spacetime_row("spacetime %.0f Hz, exclusive, symmetry 0.01 (ours)", hz, cap.D);
      fg::WeightSolveOptions o = spacetime(hz);
      if (hz == 6.0) {
        o.lookahead = 6;
        rows.push_back(timed("causal 6 Hz, lookahead 6 frames = 100 ms (ours)",
                             [&](fg::WeightSolveReport& rep) {
                               return fg::solve_shape_weights(cap.B, cap.D, o, rel, &rep);
                             }));
      }
    }
    // The cutoff chosen per shot by markers held out of the solve (smoothing_hz auto; 5 folds
    // dealt over all markers), then the solve at it: the time is both.
    auto auto_row = [&](const char* label, const MatrixXd& D) {
      rows.push_back(timed(label, [&](fg::WeightSolveReport& rep) {
        fg::WeightSolveOptions o;
        o.exclusive = true;
        o.symmetry = 0.01;
        o.fps = cap.fps;
        const Eigen::Index M = static_cast<Eigen::Index>(cap.landmarks.size());
        o.smoothing_hz =
            fg::choose_smoothing_cutoff(cap.B, D, MatrixXd::Ones(M, D.cols()), o, rel).hz;
        char hz[16];
        std::snprintf(hz, sizeof hz, " %.1f", o.smoothing_hz);
        chosen_cutoffs[label] += hz;
        return fg::solve_shape_weights(cap.B, D, o, rel, &rep);
      }));
    };
    auto_row("spacetime auto cutoff, exclusive, symmetry 0.01 (ours)", cap.D);
    // Head motion removed with the expression (RetargetOptions::expression_stabilisation).
    rows.push_back(
        timed("per-frame BVLS, expression-aware head fit", [&](fg::WeightSolveReport& rep) {
          return fg::solve_shape_weights(cap.B, cap.D_expression, {}, rel, &rep);
        }));
    for (double hz : {6.0, 8.0})
      spacetime_row("spacetime %.0f Hz, expression-aware head fit (ours)", hz, cap.D_expression);
    auto_row("spacetime auto cutoff, expression-aware head fit (ours)", cap.D_expression);
    // Robust smoothing: Huber's penalty on the second differences, its scale from the noise.
    auto robust_row = [&](const char* format, double hz, const MatrixXd& D) {
      char label[96];
      std::snprintf(label, sizeof label, format, hz);
      fg::WeightSolveOptions o = spacetime(hz);
      o.robust_smoothing = true;
      rows.push_back(timed(label, [&](fg::WeightSolveReport& rep) {
        return fg::solve_shape_weights(cap.B, D, o, rel, &rep);
      }));
    };
    for (double hz : {4.0, 6.0}) robust_row("robust spacetime %.0f Hz (ours)", hz, cap.D);
    for (double hz : {3.0, 4.0, 6.0})
      robust_row("robust spacetime %.0f Hz, expression-aware head fit (ours)", hz,
                 cap.D_expression);
    // The neutral from a 1 s take instead of one frame.
    rows.push_back(timed("per-frame BVLS, expression-aware head fit, 1 s neutral take",
                         [&](fg::WeightSolveReport& rep) {
                           return fg::solve_shape_weights(cap.B, cap.D_take, {}, rel, &rep);
                         }));
    spacetime_row("spacetime %.0f Hz, expression-aware head fit, 1 s neutral take (ours)", 6.0,
                  cap.D_take);
    auto_row("spacetime auto cutoff, expression-aware head fit, 1 s neutral take (ours)",
             cap.D_take);
    robust_row("robust spacetime %.0f Hz, expression-aware head fit, 1 s neutral take (ours)", 4.0,
               cap.D_take);
    // Gains: jawOpen and the blinks × 1.25 (a TD's exaggeration).
    VectorXd gain = unit;
    for (const char* name : {"jawOpen", "eyeBlink_L", "eyeBlink_R"})
      gain[cap.rig.find_shape(name)] = 1.25;
    rows.push_back(timed("A2F-style, gains 1.25 after the solve", [&](fg::WeightSolveReport&) {
      return a2f_baseline(cap.B, cap.D, rel, 1.0, gain);
    }));
    {
      fg::ShapeRelations folded = rel;
      folded.multiplier = gain;
      const fg::WeightSolveOptions o = spacetime(6.0);
      rows.push_back(
          timed("spacetime 6 Hz, gains 1.25 folded in (ours)", [&](fg::WeightSolveReport& rep) {
            return fg::solve_shape_weights(cap.B, cap.D, o, folded, &rep);
          }));
    }
    if (labels.empty()) {
      for (const Row& r : rows) labels.push_back(r.label);
      sums.resize(rows.size());
      times.assign(rows.size(), 0.0);
      reports.resize(rows.size());
    }
    for (size_t i = 0; i < rows.size(); ++i) {
      const Metrics m = measure(cap, rel, rows[i].W);
      sums[i].violations = std::max(sums[i].violations, m.violations);
      sums[i].out_of_range = std::max(sums[i].out_of_range, m.out_of_range);
      sums[i].jitter_ratio += m.jitter_ratio / g_seeds;
      sums[i].rms += m.rms / g_seeds;
      sums[i].blink_error = std::max(sums[i].blink_error, m.blink_error);
      times[i] += rows[i].seconds / g_seeds / static_cast<double>(rows[i].W.rows());
      reports[i].kkt_residual = std::max(reports[i].kkt_residual, rows[i].report.kkt_residual);
      reports[i].newton_iterations =
          std::max(reports[i].newton_iterations, rows[i].report.newton_iterations);
      reports[i].smooth_rounds = std::max(reports[i].smooth_rounds, rows[i].report.smooth_rounds);
    }
  }
  for (size_t i = 0; i < labels.size(); ++i)
    std::printf("| %s | %d | %d | %.2f× | %.3f | %.1f%% | %.1f µs | %.1e | %d (%d) |\n",
                labels[i].c_str(), sums[i].violations, sums[i].out_of_range, sums[i].jitter_ratio,
                10 * sums[i].rms, 100 * sums[i].blink_error, 1e6 * times[i],
                reports[i].kkt_residual, reports[i].newton_iterations, reports[i].smooth_rounds);
  for (const auto& [label, cutoffs] : chosen_cutoffs)
    std::printf("\n%s: cutoffs chosen (Hz, per seed):%s", label.c_str(), cutoffs.c_str());
  std::printf("\n");
  print_blink_information(B, blink, 0.05, blink_peaks);
}

// --- timings -----------------------------------------------------------------------------------

const fg::bench::IctCaptureProblem& capture_problem() {
  static const fg::bench::IctCaptureProblem p = fg::bench::ict_capture_problem();
  return p;
}

fg::ShapeRelations relations_of(const std::vector<std::string>& names) {
  return fg::resolve_shape_relations({}, names);
}

// Per frame, warm, exclusive pairs and symmetry on (the ICT capture problem of
// bench_bounded_lsq): the solve of solve_shape_weights' per-frame pass.
void BM_FrameWarmPairsSymmetry(benchmark::State& state) {
  const auto& p = capture_problem();
  if (p.B.size() == 0) return state.SkipWithError("../shared/data is absent");
  const fg::ShapeRelations rel = relations_of(p.shape_names);
  const double mean_diagonal = p.B.colwise().squaredNorm().mean();
  MatrixXd B(p.B.rows() + static_cast<Eigen::Index>(rel.symmetry.size()), p.B.cols());
  B.topRows(p.B.rows()) = p.B;
  B.bottomRows(static_cast<Eigen::Index>(rel.symmetry.size())).setZero();
  for (size_t i = 0; i < rel.symmetry.size(); ++i) {
    const double root = std::sqrt(0.01 * mean_diagonal * rel.symmetry[i].weight);
    B(p.B.rows() + static_cast<Eigen::Index>(i), rel.symmetry[i].left) = root;
    B(p.B.rows() + static_cast<Eigen::Index>(i), rel.symmetry[i].right) = -root;
  }
  fg::BoundedLsqOptions o;
  o.l2 = p.l2;
  const fg::BoundedLsqSolver solver(B, o);
  const MatrixXd BtD = B.topRows(p.B.rows()).transpose() * p.D;
  fg::BoundedLsqState warm;
  Eigen::Index f = 0;
  long relaxations = 0;
  for (auto _ : state) {
    const fg::ExclusiveResult r = fg::solve_exclusive_frame(
        solver, BtD.col(f), p.D.col(f).squaredNorm(), rel.exclusive, warm, nullptr, {});
    relaxations += r.relaxations;
    benchmark::DoNotOptimize(r.result.w.data());
    f = (f + 1) % p.D.cols();
  }
  state.counters["relaxations"] =
      benchmark::Counter(static_cast<double>(relaxations), benchmark::Counter::kAvgIterations);
}

// 10⁴ frames × 53 shapes (the capture played forwards and backwards), the spacetime solve alone,
// warm-started from the per-frame solution as solve_shape_weights does.
void BM_Spacetime10k(benchmark::State& state) {
  const auto& p = capture_problem();
  if (p.B.size() == 0) return state.SkipWithError("../shared/data is absent");
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<size_t>(threads));
  const Eigen::Index F = 10000, period = 2 * (p.D.cols() - 1);
  MatrixXd D(p.D.rows(), F);
  for (Eigen::Index f = 0; f < F; ++f) {
    const Eigen::Index i = f % period;
    D.col(f) = p.D.col(i < p.D.cols() ? i : period - i);
  }
  fg::SpacetimeProblem sp;
  sp.H = p.B.transpose() * p.B;
  sp.H.diagonal().array() += p.l2;
  sp.G = p.B.transpose() * D;
  sp.lower = MatrixXd::Zero(p.B.cols(), F);
  sp.upper = MatrixXd::Ones(p.B.cols(), F);
  fg::SpacetimeOptions so;
  so.second_difference = smoothing_for_cutoff(6.0, 60.0) * p.B.colwise().squaredNorm().mean();
  fg::BoundedLsqOptions bo;
  bo.l2 = p.l2;
  const MatrixXd warm = fg::solve_bounded_lsq_batch(fg::BoundedLsqSolver(p.B, bo), D).W.transpose();
  so.admm = state.range(1) != 0;
  double kkt = 0;
  int iterations = 0, admm_iterations = 0;
  for (auto _ : state) {
    const fg::SpacetimeResult r = fg::solve_spacetime_lsq(sp, so, &warm);
    kkt = r.kkt_residual;
    iterations = r.iterations;
    admm_iterations = r.admm_iterations;
    benchmark::DoNotOptimize(r.W.data());
  }
  state.counters["kkt"] = kkt;
  state.counters["newton_steps"] = iterations;
  state.counters["admm_steps"] = admm_iterations;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  bool table = true;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--seeds=", 8) == 0) {
      g_seeds = std::max(1, std::atoi(argv[i] + 8));
    } else if (std::strcmp(argv[i], "--no-table") == 0) {
      table = false;
    } else {
      args.push_back(argv[i]);
    }
  }
  argc = static_cast<int>(args.size());
  argv = args.data();
  if (table) print_table();
  benchmark::RegisterBenchmark("FrameWarm/exclusive_pairs+symmetry/ict_204x53",
                               BM_FrameWarmPairsSymmetry)
      ->Unit(benchmark::kMicrosecond);
  // Args: threads, ADMM (1) or the exact steps alone (0: minutes; run it by its own name).
  for (int threads : {1, 2})
    benchmark::RegisterBenchmark("Spacetime/10000x53", BM_Spacetime10k)
        ->Args({threads, 1})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(2);
  benchmark::RegisterBenchmark("ExactStepsOnly/10000x53", BM_Spacetime10k)
      ->Args({1, 0})
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->Iterations(1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
