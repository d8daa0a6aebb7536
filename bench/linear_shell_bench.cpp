// Linear shell speed: factor once per (mesh, region, constraint set), then one solve per shape.
//   bench_linear_shell --benchmark_min_time=1
//   bench_linear_shell --export=DIR   also writes the ICT systems (the free vertices' matrix, a
//                                     right-hand side and LinearShell's solution of it) to DIR for
//                                     bench/peer_scipy_shell.py, which factors them with SciPy
// ICT face (../shared/data, skipped when absent): the whole face with its 68 landmarks
// constrained, and the lower face (below the nose tip) with its 37 jaw and mouth landmarks.
// Procedural wavy quad grids of ~10k / 50k / 100k vertices, whole mesh free, 64 constraints.
// ShellFactor is LinearShell's constructor (system and factor); ShellCholmod factors its free
// vertices' matrix alone with core/sparse_cholesky (CHOLMOD, what LinearShell uses), ShellLdlt the
// same matrix with Eigen's SimplicialLDLT, the solver it replaced: side by side in one run.
#include <benchmark/benchmark.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/obj.hpp"
#include "core/laplacian.hpp"
#include "core/linear_shell.hpp"
#include "core/sparse_cholesky.hpp"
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

// The free vertices' system LinearShell factors, rebuilt from the public operators with its free
// set (core/linear_shell.cpp, restricted_system, default ShellOptions): A_ff = ks·L(f,f) +
// kb·L(:,f)ᵀ·M̂⁻¹·L(:,f) and A_fc the same with the constrained columns, M̂ the lumped mass over its
// mean. export_systems checks it against LinearShell::solve.
struct ShellSystem {
  Eigen::SparseMatrix<double> A_ff, A_fc;
};

ShellSystem shell_system(const ShellCase& c, const fg::LinearShell& shell) {
  const fg::ShellOptions o;
  const fg::Triangles T = c.mesh.triangulate();
  const Eigen::SparseMatrix<double> L = fg::cotangent_laplacian(c.mesh.V, T, o.cotangent);
  const Eigen::VectorXd mass = fg::lumped_mass(c.mesh.V, T);
  const double mean_mass = mass.sum() / static_cast<double>((mass.array() > 0).count());
  Eigen::VectorXd inverse_mass(mass.size());
  for (Eigen::Index v = 0; v < mass.size(); ++v)
    inverse_mass[v] = mass[v] > 0 ? mean_mass / mass[v] : 0.0;
  auto columns = [&](const std::vector<int>& vertices) {
    std::vector<Eigen::Triplet<double>> ones;
    for (size_t k = 0; k < vertices.size(); ++k)
      ones.emplace_back(vertices[k], static_cast<int>(k), 1.0);
    Eigen::SparseMatrix<double> P(L.rows(), static_cast<Eigen::Index>(vertices.size()));
    P.setFromTriplets(ones.begin(), ones.end());
    return P;
  };
  const Eigen::SparseMatrix<double> P_free = columns(shell.free_vertices());
  const Eigen::SparseMatrix<double> P_constrained = columns(shell.constrained_vertices());
  const Eigen::SparseMatrix<double> L_free = L * P_free, L_constrained = L * P_constrained;
  const Eigen::SparseMatrix<double> weighted = inverse_mass.asDiagonal() * L_free;
  ShellSystem s;
  s.A_ff = o.ks * Eigen::SparseMatrix<double>(P_free.transpose() * L_free) +
           o.kb * Eigen::SparseMatrix<double>(weighted.transpose() * L_free);
  s.A_fc = o.ks * Eigen::SparseMatrix<double>(P_free.transpose() * L_constrained) +
           o.kb * Eigen::SparseMatrix<double>(weighted.transpose() * L_constrained);
  s.A_ff.makeCompressed();
  return s;
}

// The factorisation alone, as LinearShell does it (SimplicialLDLT of A_ff).
void ldlt(benchmark::State& state, const ShellCase* c) {
  if (!c) return state.SkipWithError("ICT face data absent (../shared/data/ict-face)");
  const fg::LinearShell shell(c->mesh, c->region, c->constraints);
  const ShellSystem s = shell_system(*c, shell);
  for (auto _ : state) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor(s.A_ff);
    benchmark::DoNotOptimize(factor.info());
  }
  report(state, *c, shell.num_free());
  state.counters["nonzeros"] = static_cast<double>(s.A_ff.nonZeros());
}

// The same matrix by SparseCholesky (what LinearShell factors with), CHOLMOD's choice of method.
void cholmod(benchmark::State& state, const ShellCase* c, fg::SparseCholesky::Method method) {
  if (!c) return state.SkipWithError("ICT face data absent (../shared/data/ict-face)");
  const fg::LinearShell shell(c->mesh, c->region, c->constraints);
  const ShellSystem s = shell_system(*c, shell);
  fg::SparseCholesky factor;
  for (auto _ : state) benchmark::DoNotOptimize(factor.compute(s.A_ff, method));
  report(state, *c, shell.num_free());
  state.counters["supernodal"] = factor.supernodal();
}

template <class T>
void write_array(const std::filesystem::path& path, const T* data, size_t count) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(count * sizeof(T)));
}

// Per ICT case NAME: NAME.json (sizes), NAME_indptr.bin / NAME_indices.bin (int32) and
// NAME_data.bin (double) of A_ff in CSC (both triangles), NAME_rhs.bin (−A_fc·d for a random
// displacement d of the constraints, #free×3 column-major) and NAME_x.bin (LinearShell::solve's
// free rows for d, the same layout). Throws when the rebuilt system does not reproduce the solve.
void export_systems(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  nlohmann::json index = nlohmann::json::array();
  for (const auto& [name, c] :
       {std::pair{"ict_face", ict_case(false)}, std::pair{"ict_lower_face", ict_case(true)}}) {
    if (!c) {
      std::cerr << "ICT face data absent (../shared/data/ict-face): nothing exported\n";
      return;
    }
    const fg::LinearShell shell(c->mesh, c->region, c->constraints);
    const ShellSystem s = shell_system(*c, shell);
    const fg::Positions d = random_displacements(static_cast<int>(c->constraints.size()), 1);
    const Eigen::MatrixXd rhs = -(s.A_fc * Eigen::MatrixXd(d));
    const fg::Positions solved = shell.solve(d);
    Eigen::MatrixXd x(shell.num_free(), 3);
    for (int k = 0; k < shell.num_free(); ++k) x.row(k) = solved.row(shell.free_vertices()[k]);
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> check(s.A_ff);
    const double error = (check.solve(rhs) - x).norm() / x.norm();
    if (!(error < 1e-9))
      throw std::runtime_error(std::string(name) + ": the rebuilt shell system does not " +
                               "reproduce LinearShell::solve (relative error " +
                               std::to_string(error) + ")");
    const std::string base = (folder / name).string();
    std::vector<int> indptr(s.A_ff.outerIndexPtr(), s.A_ff.outerIndexPtr() + s.A_ff.cols() + 1);
    write_array(base + "_indptr.bin", indptr.data(), indptr.size());
    write_array(base + "_indices.bin", s.A_ff.innerIndexPtr(),
                static_cast<size_t>(s.A_ff.nonZeros()));
    write_array(base + "_data.bin", s.A_ff.valuePtr(), static_cast<size_t>(s.A_ff.nonZeros()));
    write_array(base + "_rhs.bin", rhs.data(), static_cast<size_t>(rhs.size()));
    write_array(base + "_x.bin", x.data(), static_cast<size_t>(x.size()));
    index.push_back({{"name", name},
                     {"vertices", c->mesh.num_vertices()},
                     {"free", shell.num_free()},
                     {"constraints", c->constraints.size()},
                     {"nonzeros", s.A_ff.nonZeros()}});
  }
  std::ofstream(folder / "systems.json") << index.dump(1) << "\n";
  std::cerr << "exported the ICT shell systems to " << folder << "\n";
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
void BM_ShellLdlt_IctFace(benchmark::State& state) {
  ldlt(state, ict_case(false));
}
void BM_ShellLdlt_IctLowerFace(benchmark::State& state) {
  ldlt(state, ict_case(true));
}
void BM_ShellFactor_IctLowerFace(benchmark::State& state) {
  factor(state, ict_case(true));
}
void BM_ShellSolve_IctLowerFace(benchmark::State& state) {
  solve(state, ict_case(true));
}
// The last argument: 0 CHOLMOD's choice (as LinearShell), 1 simplicial, 2 supernodal.
fg::SparseCholesky::Method method_arg(const benchmark::State& state, int index) {
  return static_cast<fg::SparseCholesky::Method>(state.range(index));
}
void BM_ShellCholmod_IctFace(benchmark::State& state) {
  cholmod(state, ict_case(false), method_arg(state, 0));
}
void BM_ShellCholmod_IctLowerFace(benchmark::State& state) {
  cholmod(state, ict_case(true), method_arg(state, 0));
}
void BM_ShellCholmod_Grid(benchmark::State& state) {
  cholmod(state, grid(state.range(0)), method_arg(state, 1));
}
void BM_ShellLdlt_Grid(benchmark::State& state) {
  ldlt(state, grid(state.range(0)));
}
void BM_ShellFactor_Grid(benchmark::State& state) {
  factor(state, grid(state.range(0)));
}
void BM_ShellSolve_Grid(benchmark::State& state) {
  solve(state, grid(state.range(0)));
}

// Grid sizes: 99² → 10,000, 223² → 50,176, 316² → 100,489 vertices.
BENCHMARK(BM_ShellFactor_IctFace)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellSolve_IctFace)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellLdlt_IctFace)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellFactor_IctLowerFace)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellSolve_IctLowerFace)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellLdlt_IctLowerFace)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellFactor_Grid)
    ->Arg(99)
    ->Arg(223)
    ->Arg(316)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellCholmod_IctFace)
    ->DenseRange(0, 2)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellCholmod_IctLowerFace)
    ->DenseRange(0, 2)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellCholmod_Grid)
    ->ArgsProduct({{99, 223, 316}, {0, 1, 2}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellLdlt_Grid)
    ->Arg(99)
    ->Arg(223)
    ->Arg(316)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShellSolve_Grid)
    ->Arg(99)
    ->Arg(223)
    ->Arg(316)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--export=", 9) == 0) {
      export_systems(argv[i] + 9);
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
