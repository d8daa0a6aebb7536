// Issue 13's acceptance bench: full-face accuracy on held-out ICT identity pairs
// (tests/support/ict_pairs.hpp), each run as a mesh source and as a marker-only capture.
//
//   bench_retarget_pairs                 the held-out pairs: base, paper, default, oracle (and
//                                        marker-only greedy, the opt-in for mocap)
//   bench_retarget_pairs --tuning        the tuning pairs instead
//   bench_retarget_pairs --all-variants  also the research variants
//   bench_retarget_pairs --seed N        one pair
//   bench_retarget_pairs --per-frame     also each frame: held-out marker RMS (base, final) and
//                                        true full-face RMS (base, final)
//   bench_retarget_pairs --noise-mm X    the marker-only captures' noise σ (default 0.2 mm)
//
// Figures: full-face RMS against the truth (mean over frames of the per-frame RMS over every
// target vertex), its ratio to the base retarget of the same source and to the oracle (the target
// with all 53 shapes, base solve at the markers), frames more than 5% worse than the base, shapes
// added, wall time of retarget(), surface jitter (mean RMS of the second time difference) relative
// to the truth's, and the spacetime cutoff the final solve ran with (auto: chosen per shot) and
// the milliseconds of retarget() that choosing it took.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "core/retarget.hpp"
#include "tests/support/ict_pairs.hpp"

namespace {

using fg::RetargetOptions;
using fg::RetargetResult;

struct Variant {
  std::string label;
  bool mocap;
  std::function<void(RetargetOptions&)> set;
  bool research = false;  // printed with --all-variants only
};

RetargetOptions base_options() {
  RetargetOptions o;
  o.strategy = fg::SupplementalStrategy::None;
  o.residuals = fg::ResidualMode::Markers;
  o.mirror_shapes = false;
  o.smoothing_hz = 0;
  o.choose_stabilisation = false;  // the base is the rigid head's
  return o;
}

const std::vector<Variant>& variants() {
  using fg::ResidualMode;
  using fg::SupplementalStrategy;
  static const std::vector<Variant> v = {
      {"mesh  base", false, [](RetargetOptions& o) { o = base_options(); }},
      {"mesh  paper", false, [](RetargetOptions& o) { o = fg::paper_options(); }},
      {"mesh  default", false, [](RetargetOptions&) {}},
      {"mesh  dense per_frame", false,
       [](RetargetOptions& o) {
         o.residuals = ResidualMode::Dense;
         o.strategy = SupplementalStrategy::PerFrame;
       },
       true},
      {"mesh  dense greedy 16", false,
       [](RetargetOptions& o) {
         o.residuals = ResidualMode::Dense;
         o.strategy = SupplementalStrategy::Greedy;
         o.max_new_shapes = 16;
       },
       true},
      {"mesh  no mirror", false, [](RetargetOptions& o) { o.mirror_shapes = false; }, true},
      {"mocap base", true, [](RetargetOptions& o) { o = base_options(); }},
      {"mocap paper", true, [](RetargetOptions& o) { o = fg::paper_options(); }},
      {"mocap default", true, [](RetargetOptions&) {}},
      {"mocap default unsmoothed", true, [](RetargetOptions& o) { o.smoothing_hz = 0; }},
      {"mocap greedy", true, [](RetargetOptions& o) { o.strategy = SupplementalStrategy::Greedy; }},
      {"mocap base, expr. stab.", true,
       [](RetargetOptions& o) {
         o = base_options();
         o.expression_stabilisation = true;
       },
       true},
      {"mocap default, expr. stab.", true,
       [](RetargetOptions& o) { o.expression_stabilisation = true; }, true},
      {"mocap default, rigid head", true,
       [](RetargetOptions& o) { o.choose_stabilisation = false; }, true},
      {"mocap greedy unvalidated", true,
       [](RetargetOptions& o) {
         o.strategy = SupplementalStrategy::Greedy;
         o.validate_shapes = false;
       },
       true},
      {"mocap greedy no mirror", true,
       [](RetargetOptions& o) {
         o.strategy = SupplementalStrategy::Greedy;
         o.mirror_shapes = false;
       },
       true},
      {"mocap smooth 4 Hz", true, [](RetargetOptions& o) { o.smoothing_hz = 4; }, true},
      {"mocap smooth 6 Hz", true, [](RetargetOptions& o) { o.smoothing_hz = 6; }, true},
      {"mocap smooth 8 Hz", true, [](RetargetOptions& o) { o.smoothing_hz = 8; }, true},
      {"mocap greedy shell", true,
       [](RetargetOptions& o) {
         o.strategy = SupplementalStrategy::Greedy;
         o.marker_field = fg::MarkerField::Shell;
       },
       true},
  };
  return v;
}

double mean_surface(const RetargetResult& r) {
  return fg::summarize(r, fg::ErrorKind::SurfaceFinal).mean;
}

// Mean over frames of the RMS over vertices of the second time difference of the frames.
double jitter(const std::vector<fg::Positions>& P) {
  double sum = 0;
  for (size_t f = 1; f + 1 < P.size(); ++f)
    sum += std::sqrt((P[f - 1] - 2 * P[f] + P[f + 1]).rowwise().squaredNorm().mean());
  return P.size() > 2 ? sum / double(P.size() - 2) : 0.0;
}

// The retarget's surface jitter relative to the truth's.
double jitter_ratio(const RetargetResult& r, const fg::Animation& truth) {
  std::vector<fg::Positions> frames;
  for (int f = 0; f < r.weights.num_frames(); ++f) frames.push_back(r.target_frame(f));
  return jitter(frames) / jitter(truth.frames);
}

// Spearman rank correlation of two equally long series (ties by order; the series are continuous).
double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& x) {
    std::vector<size_t> order(x.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t p, size_t q) { return x[p] < x[q]; });
    Eigen::VectorXd r(static_cast<Eigen::Index>(x.size()));
    for (size_t i = 0; i < order.size(); ++i) r(static_cast<Eigen::Index>(order[i])) = double(i);
    return r;
  };
  Eigen::VectorXd ra = ranks(a), rb = ranks(b);
  ra.array() -= ra.mean();
  rb.array() -= rb.mean();
  return ra.dot(rb) / std::sqrt(ra.squaredNorm() * rb.squaredNorm());
}

struct Row {
  double held_out_base = 0, held_out_final = 0;  // mean held-out marker RMS
  double rho = 0;  // held-out marker error against the true full-face error, per frame
  double rms = 0;
  double jitter = 0;     // surface jitter relative to the truth's
  double cutoff_hz = 0;  // the spacetime cutoff the final solve ran with
  double ms = 0;
  double cutoff_ms = 0;  // of which choosing the cutoff (auto)
  int worse = 0;
  size_t added = 0;
  std::string mirrors;    // the mirror images kept, by name (and their error against the truth)
  std::string per_frame;  // with --per-frame: frame, held-out base/final, true base/final
  std::string chosen;     // the head stabilisation kept, where the defaults chose one
};

Row run(const fg::RetargetCase& c, RetargetOptions o, const fg::testing::IctPair& p, bool mocap,
        const RetargetResult* base, bool per_frame) {
  if (mocap) {
    o.neutral_markers = p.mocap_neutral;
    o.stable_markers = p.stable_markers;
  }
  const auto start = std::chrono::steady_clock::now();
  const RetargetResult r = fg::retarget(c, o);
  Row row;
  row.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  row.rms = mean_surface(r);
  row.jitter = jitter_ratio(r, *c.truth);
  row.cutoff_hz = r.weights.smoothing_hz;
  for (const auto& [stage, ms] : r.timings_ms)  // each candidate's, where the head fit was chosen
    if (stage == "smoothing_cutoff" || stage.ends_with(" smoothing_cutoff")) row.cutoff_ms += ms;
  row.added = r.added.size();
  if (r.choice) row.chosen = r.choice->chosen_name();
  for (const fg::AddedShape& a : r.added)
    if (!a.mirror_of.empty()) {
      row.mirrors += " " + a.name;
      const int truth = p.oracle_target.find_shape(a.name);
      const int mine = r.target.find_shape(a.name);
      if (truth >= 0) {  // its distance to the true missing shape, relative to that shape
        const auto& t = p.oracle_target.deltas[truth];
        char buf[64];
        std::snprintf(buf, sizeof buf, "(%.3f)", (r.target.deltas[mine] - t).norm() / t.norm());
        row.mirrors += buf;
      }
    }
  std::vector<double> held_out, truth;
  for (const fg::FrameReport& fr : r.frames) {
    held_out.push_back(fr.held_out_final);
    truth.push_back(fr.surface_final->rms);
  }
  row.rho = spearman(held_out, truth);
  row.held_out_base = fg::summarize(r, fg::ErrorKind::HeldOutBase).mean;
  row.held_out_final = fg::summarize(r, fg::ErrorKind::HeldOutFinal).mean;
  if (base)
    for (size_t f = 0; f < r.frames.size(); ++f)
      row.worse += r.frames[f].surface_final->rms > 1.05 * base->frames[f].surface_final->rms;
  for (size_t f = 0; per_frame && f < r.frames.size(); ++f) {
    const fg::FrameReport& fr = r.frames[f];
    char line[160];
    std::snprintf(line, sizeof line, "%-8s   frame %4d  held-out %.5f %.5f  true %.5f %.5f\n", "",
                  fr.frame_number, fr.held_out_base, fr.held_out_final, fr.surface_base->rms,
                  fr.surface_final->rms);
    row.per_frame += line;
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  bool tuning = false, all = false, per_frame = false;
  fg::testing::IctPairOptions pair_options;
  std::string filter;
  std::vector<std::uint64_t> seeds;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--tuning")) tuning = true;
    if (!std::strcmp(argv[i], "--all-variants")) all = true;
    if (!std::strcmp(argv[i], "--per-frame")) per_frame = true;
    if (!std::strcmp(argv[i], "--filter") && i + 1 < argc) filter = argv[++i];
    if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seeds.push_back(std::stoull(argv[++i]));
    if (!std::strcmp(argv[i], "--noise-mm") && i + 1 < argc)
      pair_options.noise_cm = std::stod(argv[++i]) / 10;
  }
  if (!fg::testing::ict_data_available()) {
    std::printf("ICT data not found under %s: nothing to measure\n", FACEGRAPH_DATA_DIR);
    return 0;
  }
  if (seeds.empty()) {
    if (tuning)
      seeds.assign(fg::testing::kTuningPairSeeds.begin(), fg::testing::kTuningPairSeeds.end());
    else
      seeds.assign(fg::testing::kHeldOutPairSeeds.begin(), fg::testing::kHeldOutPairSeeds.end());
  }
  std::printf("%-8s %-24s %9s %7s %7s %6s %5s %6s %8s %8s %8s %7s %5s %6s\n", "pair", "method",
              "surface", "/base", "/oracle", "worse", "new", "rho", "ms", "heldout", "/base",
              "jitter", "hz", "hz ms");
  for (std::uint64_t seed : seeds) {
    const fg::testing::IctPair p = fg::testing::make_ict_pair(seed, pair_options);
    const fg::RetargetResult oracle =
        fg::retarget(fg::testing::ict_pair_oracle_case(p), base_options());
    const double oracle_rms = mean_surface(oracle);
    RetargetOptions bo = base_options();
    const RetargetResult mesh_base = fg::retarget(p.mesh, bo);
    bo.neutral_markers = p.mocap_neutral;
    bo.stable_markers = p.stable_markers;
    const RetargetResult mocap_base = fg::retarget(p.mocap, bo);
    std::printf("%-8s scale %.3f, dropped:", p.label().c_str(), p.scale);
    for (const auto& d : p.dropped) std::printf(" %s", d.c_str());
    std::printf("\n");
    for (const Variant& v : variants()) {
      if (v.research && !all) continue;
      if (!filter.empty() && v.label.find(filter) == std::string::npos) continue;
      RetargetOptions o;
      v.set(o);
      const RetargetResult& base = v.mocap ? mocap_base : mesh_base;
      const Row row = run(v.mocap ? p.mocap : p.mesh, o, p, v.mocap, &base, per_frame);
      std::printf(
          "%-8s %-24s %9.5f %7.3f %7.3f %6d %5zu %6.3f %8.0f %8.4f %8.3f %7.3f %5.1f %6.0f\n", "",
          v.label.c_str(), row.rms, row.rms / mean_surface(base), row.rms / oracle_rms, row.worse,
          row.added, row.rho, row.ms, row.held_out_final, row.held_out_final / row.held_out_base,
          row.jitter, row.cutoff_hz, row.cutoff_ms);
      if (!row.mirrors.empty()) std::printf("%-8s   mirror images:%s\n", "", row.mirrors.c_str());
      if (!row.chosen.empty())
        std::printf("%-8s   head stabilisation: %s\n", "", row.chosen.c_str());
      std::fputs(row.per_frame.c_str(), stdout);
    }
    int oracle_worse = 0;
    for (size_t f = 0; f < oracle.frames.size(); ++f)
      oracle_worse +=
          oracle.frames[f].surface_final->rms > 1.05 * mesh_base.frames[f].surface_final->rms;
    std::printf("%-8s %-24s %9.5f %7.3f %7.3f %6d\n", "", "oracle", oracle_rms,
                oracle_rms / mean_surface(mesh_base), 1.0, oracle_worse);
    std::fflush(stdout);
  }
  return 0;
}
