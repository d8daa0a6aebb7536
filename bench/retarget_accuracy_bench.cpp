// Accuracy and speed of the whole retarget pipeline (core/retarget), issue 3 "Accuracy":
//   - the procedural sample (samples/): base NNLS vs supplemental shapes (markers / dense
//     residuals, each strategy) vs the oracle (the target with its own version of every shape);
//   - the ICT-FaceKit case (tests/support/ict_case.hpp) when ../shared/data is present.
// Each table row: marker RMS and full-surface RMS against the truth, mean over frames and worst
// frame, over all frames and over the flagged (problematic) frames, and the shapes added.
//
//   bench_retarget_accuracy                          accuracy tables, then Google Benchmark timings
//   bench_retarget_accuracy --benchmark_filter=NONE  accuracy tables only
#include <benchmark/benchmark.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/retarget.hpp"
#include "samples/sample_case.hpp"
#include "tests/support/ict_case.hpp"

namespace {

using fg::ErrorKind;
using fg::RetargetOptions;
using fg::RetargetResult;
using fg::summarize;

struct Variant {
  std::string label;
  fg::ResidualMode residuals;
  fg::SupplementalStrategy strategy;
  int budget = 8;
  bool mocap = false;  // the source seen as markers only (item 7), neutral from a separate capture
};

// The case as a marker-only capture of the same performance: the source's marker vertices per
// frame, the source neutral's markers as the separate neutral capture.
fg::RetargetCase as_mocap(const fg::RetargetCase& c, Eigen::MatrixXd* neutral_markers) {
  fg::RetargetCase m = c;
  m.source_neutral.reset();
  m.source.kind = fg::Animation::Kind::MarkersOnly;
  m.source.marker_names.clear();
  const std::vector<int> rows = c.markers.source_vertices();
  for (auto& marker : m.markers.markers) {
    m.source.marker_names.push_back(marker.name);
    marker.source_marker = marker.name;
    marker.source_vertex = -1;
  }
  auto gather = [&](const fg::Positions& P) {
    fg::Positions out(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = P.row(rows[i]);
    return out;
  };
  for (size_t f = 0; f < m.source.frames.size(); ++f)
    m.source.frames[f] = gather(c.source.frames[f]);
  *neutral_markers = gather(c.source_neutral->V);
  return m;
}

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {
      {"base (NNLS)", fg::ResidualMode::Markers, fg::SupplementalStrategy::None},
      {"supplemental (paper)", fg::ResidualMode::Markers, fg::SupplementalStrategy::PerFrame},
      {"dense fit only (no shapes)", fg::ResidualMode::Dense, fg::SupplementalStrategy::None},
      {"dense per_frame", fg::ResidualMode::Dense, fg::SupplementalStrategy::PerFrame},
      {"dense greedy 16", fg::ResidualMode::Dense, fg::SupplementalStrategy::Greedy, 16},
      {"dense clustered 4/region", fg::ResidualMode::Dense, fg::SupplementalStrategy::Clustered, 4},
      {"markers greedy 16", fg::ResidualMode::Markers, fg::SupplementalStrategy::Greedy, 16},
      {"mocap source (paper)", fg::ResidualMode::Markers, fg::SupplementalStrategy::PerFrame, 8,
       true},
  };
  return v;
}

std::vector<int> flagged(const RetargetResult& r) {
  std::vector<int> out;
  for (size_t f = 0; f < r.frames.size(); ++f)
    if (!r.frames[f].problematic_regions.empty()) out.push_back(static_cast<int>(f));
  return out;
}

void print_row(const std::string& label, const RetargetResult& r, bool final_weights,
               const std::vector<int>& subset) {
  const auto m = summarize(r, final_weights ? ErrorKind::MarkerFinal : ErrorKind::MarkerBase);
  const auto s = summarize(r, final_weights ? ErrorKind::SurfaceFinal : ErrorKind::SurfaceBase);
  const auto ms =
      summarize(r, final_weights ? ErrorKind::MarkerFinal : ErrorKind::MarkerBase, subset);
  const auto ss =
      summarize(r, final_weights ? ErrorKind::SurfaceFinal : ErrorKind::SurfaceBase, subset);
  // Frames more than 5% worse than the base solve (marker / surface RMS).
  int worse_markers = 0, worse_surface = 0;
  for (const fg::FrameReport& fr : r.frames) {
    worse_markers += final_weights && fr.marker_final.rms > 1.05 * fr.marker_base.rms + 1e-12;
    worse_surface += final_weights && fr.surface_final->rms > 1.05 * fr.surface_base->rms + 1e-12;
  }
  std::printf("%-26s %9.5f %9.5f  %9.5f %9.5f  | %9.5f %9.5f  %4zu  %3d/%-3d\n", label.c_str(),
              m.mean, m.worst, s.mean, s.worst, ms.mean, ss.mean,
              final_weights ? r.added.size() : size_t{0}, worse_markers, worse_surface);
}

// Runs every variant on `c` (and the oracle case with strategy none), printing one table.
void accuracy_table(const std::string& title, const fg::RetargetCase& c,
                    const fg::RetargetCase& oracle) {
  std::printf("\n%s\n", title.c_str());
  std::printf("%-26s %9s %9s  %9s %9s  | %9s %9s  %4s  %s\n", "", "marker", "marker", "surface",
              "surface", "flagged", "flagged", "new", "worse>5%");
  std::printf("%-26s %9s %9s  %9s %9s  | %9s %9s  %4s  %s\n", "", "mean", "worst", "mean", "worst",
              "marker", "surface", "", "m/s");
  std::vector<int> subset;
  for (const Variant& v : variants()) {
    RetargetOptions o;
    o.residuals = v.residuals;
    o.strategy = v.strategy;
    o.max_new_shapes = v.budget;
    RetargetResult r;
    if (v.mocap) {
      Eigen::MatrixXd neutral;
      const fg::RetargetCase mocap = as_mocap(c, &neutral);
      o.neutral_markers = fg::Positions(neutral);
      r = fg::retarget(mocap, o);
    } else {
      r = fg::retarget(c, o);
    }
    if (subset.empty()) subset = flagged(r);  // the flagged frames do not depend on the variant
    print_row(
        v.label, r,
        v.strategy != fg::SupplementalStrategy::None || v.residuals == fg::ResidualMode::Dense,
        subset);
  }
  RetargetOptions none;
  none.strategy = fg::SupplementalStrategy::None;
  print_row("oracle (all shapes)", fg::retarget(oracle, none), false, subset);
  std::printf("flagged frames: %zu of %d\n", subset.size(), c.source.num_frames());
}

struct Cases {
  fg::samples::SampleCase sample;
  fg::RetargetCase sample_case, sample_oracle;
  std::unique_ptr<fg::testing::IctCase> ict;
  fg::RetargetCase ict_oracle;
};

Cases& cases() {
  static Cases* c = [] {
    auto* out = new Cases{fg::samples::make_sample_case({}), {}, {}, nullptr, {}};
    out->sample_case = out->sample.to_retarget_case();
    out->sample_oracle = out->sample_case;
    out->sample_oracle.target = out->sample.target_truth_rig;
    if (fg::testing::ict_data_available()) {
      out->ict = std::make_unique<fg::testing::IctCase>(fg::testing::make_ict_case());
      out->ict_oracle = fg::testing::ict_oracle_case(*out->ict);
    }
    return out;
  }();
  return *c;
}

void run_retarget(benchmark::State& state, const fg::RetargetCase& c, fg::ResidualMode mode) {
  RetargetOptions o;
  o.residuals = mode;
  for (auto _ : state) benchmark::DoNotOptimize(fg::retarget(c, o));
  state.counters["frames"] = c.source.num_frames();
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Cases& c = cases();
  accuracy_table("procedural sample (seed 1, 100 frames; target lacks " +
                     std::to_string(c.sample.missing_shapes.size()) + " of " +
                     std::to_string(c.sample.source_rig.num_shapes()) + " shapes)",
                 c.sample_case, c.sample_oracle);
  if (c.ict) {
    accuracy_table(
        "ICT-FaceKit (33 of 53 shapes, 180 frames of dao_arkit_weights.csv, 68 landmarks)",
        c.ict->c, c.ict_oracle);
  } else {
    std::printf("\nICT data not found under %s: ICT table skipped\n", FACEGRAPH_DATA_DIR);
  }
  std::fflush(stdout);

  benchmark::RegisterBenchmark("retarget/sample/markers", [&](benchmark::State& s) {
    run_retarget(s, c.sample_case, fg::ResidualMode::Markers);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("retarget/sample/dense", [&](benchmark::State& s) {
    run_retarget(s, c.sample_case, fg::ResidualMode::Dense);
  })->Unit(benchmark::kMillisecond);
  if (c.ict) {
    benchmark::RegisterBenchmark("retarget/ict/markers", [&](benchmark::State& s) {
      run_retarget(s, c.ict->c, fg::ResidualMode::Markers);
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("retarget/ict/dense", [&](benchmark::State& s) {
      run_retarget(s, c.ict->c, fg::ResidualMode::Dense);
    })->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
