// Linear shell speed: factor once per (mesh, region, constraint set), then one solve per shape.
//   bench_linear_shell --benchmark_min_time=1
// ICT face (../shared/data, skipped when absent): the whole face with its 68 landmarks
// constrained, and the lower face (below the nose tip) with its 37 jaw and mouth landmarks.
// Procedural wavy quad grids of ~10k / 50k / 100k vertices, whole mesh free, 64 constraints.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "core/io/obj.hpp"
#include "core/linear_shell.hpp"
#include "tests/support/grid_mesh.hpp"

namespace {

struct ShellCase {
  fg::Mesh mesh;
  std::vector<int> region;
  std::vector<int> constraints;
};

const std::filesystem::path kIctDir = std::filesystem::path(FACEGRAPH_DATA_DIR) / "ict-face";

// nullptr when the ICT data are absent.
const ShellCase* ict_case(bool lower_only) {
  static const auto load = [](bool lower) -> std::unique_ptr<ShellCase> {
    if (!std::filesystem::exists(kIctDir / "generic_neutral_mesh.obj")) return nullptr;
    auto c = std::make_unique<ShellCase>();
    c->mesh = fg::read_obj(kIctDir / "generic_neutral_mesh.obj");
    std::ifstream file(kIctDir / "landmarks.json");
    const std::vector<int> landmarks =
        nlohmann::json::parse(file).at("landmarks_multipie68").get<std::vector<int>>();
    const double nose_tip_y = c->mesh.V(landmarks[30], 1);
    for (int v = 0; v < c->mesh.num_vertices(); ++v)
      if (!lower || c->mesh.V(v, 1) < nose_tip_y) c->region.push_back(v);
    for (int k = 0; k < 68; ++k)
      if (!lower || k <= 16 || k >= 48) c->constraints.push_back(landmarks[k]);
    return c;
  };
  static const std::unique_ptr<ShellCase> whole = load(false), lower = load(true);
  return lower_only ? lower.get() : whole.get();
}

ShellCase grid_case(int cells) {
  ShellCase c;
  c.mesh = fg::testing::grid_mesh(cells, cells, 10.0 / cells);
  for (int v = 0; v < c.mesh.num_vertices(); ++v) {
    c.mesh.V(v, 2) = 0.4 * std::sin(c.mesh.V(v, 0)) * std::cos(0.8 * c.mesh.V(v, 1));
    c.region.push_back(v);
  }
  for (int a = 1; a <= 8; ++a)
    for (int b = 1; b <= 8; ++b)
      c.constraints.push_back((a * cells / 9) * (cells + 1) + b * cells / 9);
  return c;
}

fg::Positions random_displacements(int rows, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0.0, 0.1);
  fg::Positions d(rows, 3);
  for (int i = 0; i < d.size(); ++i) d.data()[i] = normal(random);
  return d;
}

void report(benchmark::State& state, const ShellCase& c, int free) {
  state.counters["vertices"] = c.mesh.num_vertices();
  state.counters["free"] = free;
  state.counters["constraints"] = static_cast<double>(c.constraints.size());
}

void factor(benchmark::State& state, const ShellCase* c) {
  if (!c) return state.SkipWithError("ICT face data absent (../shared/data/ict-face)");
  int free = 0;
  for (auto _ : state) {
    const fg::LinearShell shell(c->mesh, c->region, c->constraints);
    free = shell.num_free();
    benchmark::DoNotOptimize(free);
  }
  report(state, *c, free);
}

void solve(benchmark::State& state, const ShellCase* c) {
  if (!c) return state.SkipWithError("ICT face data absent (../shared/data/ict-face)");
  const fg::LinearShell shell(c->mesh, c->region, c->constraints);
  const fg::Positions d = random_displacements(static_cast<int>(c->constraints.size()), 1);
  for (auto _ : state) benchmark::DoNotOptimize(shell.solve(d));
  report(state, *c, shell.num_free());
}

const ShellCase* grid(int cells) {
  static std::map<int, std::unique_ptr<ShellCase>> cache;
  auto& entry = cache[cells];
  if (!entry) entry = std::make_unique<ShellCase>(grid_case(cells));
  return entry.get();
}

void BM_ShellFactor_IctFace(benchmark::State& state) {
  factor(state, ict_case(false));
}
void BM_ShellSolve_IctFace(benchmark::State& state) {
  solve(state, ict_case(false));
}
void BM_ShellFactor_IctLowerFace(benchmark::State& state) {
  factor(state, ict_case(true));
}
void BM_ShellSolve_IctLowerFace(benchmark::State& state) {
  solve(state, ict_case(true));
}
void BM_ShellFactor_Grid(benchmark::State& state) {
  factor(state, grid(state.range(0)));
}
void BM_ShellSolve_Grid(benchmark::State& state) {
  solve(state, grid(state.range(0)));
}

// Grid sizes: 99² → 10,000, 223² → 50,176, 316² → 100,489 vertices.
BENCHMARK(BM_ShellFactor_IctFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellSolve_IctFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellFactor_IctLowerFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellSolve_IctLowerFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellFactor_Grid)->Arg(99)->Arg(223)->Arg(316)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellSolve_Grid)->Arg(99)->Arg(223)->Arg(316)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
