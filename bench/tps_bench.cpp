// TPS match (core/tps) on the ICT rig: 9409 vertices, 57 expression shapes, warped by the spline
// fitted on the 68 landmarks from the neutral to another identity. Falls back to a synthetic rig of
// the same size when ../shared/data is absent.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/io/obj.hpp"
#include "core/io/rig.hpp"
#include "core/tps.hpp"

namespace {

struct Case {
  std::string name;
  fg::Rig rig;
  fg::Positions from;  // #68×3 landmarks on the rig's neutral
  fg::Positions to;    // #68×3 the same landmarks on another face
  std::vector<int> landmarks;
};

fg::Positions rows_of(const fg::Positions& V, const std::vector<int>& rows) {
  fg::Positions out(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = V.row(rows[i]);
  return out;
}

Case synthetic_case() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Case c;
  c.name = "synthetic_9409x57";
  c.rig.neutral.V.resize(9409, 3);
  for (Eigen::Index i = 0; i < c.rig.neutral.V.size(); ++i)
    c.rig.neutral.V.data()[i] = 10.0 * uniform(rng);
  c.rig.neutral.face_sizes = {3};
  c.rig.neutral.face_vertices = {0, 1, 2};
  for (int k = 0; k < 57; ++k) {
    fg::Positions delta(9409, 3);
    for (Eigen::Index i = 0; i < delta.size(); ++i) delta.data()[i] = 0.1 * uniform(rng);
    c.rig.add_shape_delta("shape" + std::to_string(k), delta, "synthetic");
  }
  for (int i = 0; i < 68; ++i) c.landmarks.push_back(i * 137);
  c.from = rows_of(c.rig.neutral.V, c.landmarks);
  c.to = 1.15 * c.from;
  for (Eigen::Index i = 0; i < c.to.size(); ++i) c.to.data()[i] += 0.3 * uniform(rng);
  return c;
}

const Case& the_case() {
  static const Case c = [] {
    const std::filesystem::path ict = std::filesystem::path(FACEGRAPH_DATA_DIR) / "ict-face";
    if (!std::filesystem::exists(ict / "landmarks.json")) {
      std::cerr << "ICT data not found under " << ict << ": synthetic rig of the same size\n";
      return synthetic_case();
    }
    Case c;
    c.name = "ict_9409x57";
    c.rig = fg::read_rig_obj_folder(ict / "generic_neutral_mesh.obj", ict / "expressions");
    std::ifstream in(ict / "landmarks.json");
    c.landmarks = nlohmann::json::parse(in)["landmarks_multipie68"].get<std::vector<int>>();
    c.from = rows_of(c.rig.neutral.V, c.landmarks);
    // The ICT source face: neutral + (identity000 − neutral) − (identity002 − neutral).
    const fg::Positions a = fg::read_obj(ict / "identity000.obj").V;
    const fg::Positions b = fg::read_obj(ict / "identity002.obj").V;
    c.to = rows_of(a - b + c.rig.neutral.V, c.landmarks);
    return c;
  }();
  return c;
}

void BM_FitTps(benchmark::State& state) {
  const Case& c = the_case();
  for (auto _ : state) benchmark::DoNotOptimize(fg::fit_tps(c.from, c.to).affine.data());
  state.SetLabel(c.name + " 68 markers");
}

void BM_WarpRig(benchmark::State& state) {
  const Case& c = the_case();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<size_t>(state.range(0)));
  const fg::TpsWarp warp = fg::fit_tps(c.from, c.to);
  for (auto _ : state) {
    const fg::Rig warped = fg::warp_rig(warp, c.rig);
    benchmark::DoNotOptimize(warped.deltas.back().data());
  }
  state.SetLabel(c.name + " threads=" + std::to_string(state.range(0)));
}

// The whole TPS Match node: fit + warp of the rig.
void BM_TpsMatch(benchmark::State& state) {
  const Case& c = the_case();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<size_t>(state.range(0)));
  for (auto _ : state) {
    const fg::Rig warped = fg::warp_rig(fg::fit_tps(c.from, c.to), c.rig);
    benchmark::DoNotOptimize(warped.deltas.back().data());
  }
  state.SetLabel(c.name + " threads=" + std::to_string(state.range(0)));
}

void BM_ApplyNeutral(benchmark::State& state) {
  const Case& c = the_case();
  const fg::TpsWarp warp = fg::fit_tps(c.from, c.to);
  for (auto _ : state) benchmark::DoNotOptimize(fg::apply_tps(warp, c.rig.neutral.V).data());
  state.SetLabel(c.name + " neutral");
}

// Residuals at the markers of a region brought back through T⁻¹ (what supplemental shapes do
// per problematic frame): the 68 landmarks, moved a little off the markers.
void BM_InverseDisplacement(benchmark::State& state) {
  const Case& c = the_case();
  const fg::TpsWarp warp = fg::fit_tps(c.from, c.to);
  const fg::TpsWarp swapped = fg::fit_swapped_tps(warp);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  fg::Positions p = c.from, r(c.from.rows(), 3);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    p.data()[i] += 0.2 * normal(rng);
    r.data()[i] = 0.1 * normal(rng);
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(fg::inverse_tps_displacement(warp, p, r, {}, &swapped).data());
  state.SetLabel(c.name + " 68 points");
}

}  // namespace

BENCHMARK(BM_FitTps)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ApplyNeutral)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarpRig)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TpsMatch)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_InverseDisplacement)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
