// Bounded least squares (core/bounded_lsq) on the paper's problem size: 53 shapes × 204 rows
// (the ICT rig's 68 landmarks × xyz), frames from the real ARKit capture, and random
// well-conditioned problems of the same size.
//
//   bench_bounded_lsq                          the Google Benchmark timings
//   bench_bounded_lsq --export=DIR             also writes the problems (and fg's solutions) to DIR
//                                              for bench/peer_scipy_bvls.py, which times SciPy on
//                                              the same problems and prints the ratios
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "bench/ict_capture.hpp"
#include "core/bounded_lsq.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  std::string name;
  MatrixXd B;  // #rows×#K
  MatrixXd D;  // #rows×#F frames in time order
  double l2 = 0;
};

// Random walk of weights in [0,1] (a smooth "performance") through a random 204×53 matrix.
Problem random_problem() {
  std::mt19937 rng(42);
  std::normal_distribution<double> normal;
  Problem p{"random_204x53", MatrixXd(204, 53), MatrixXd(204, 1000), 0.0};
  for (Eigen::Index i = 0; i < p.B.size(); ++i) p.B.data()[i] = normal(rng);
  VectorXd w = VectorXd::Constant(53, 0.3);
  for (Eigen::Index f = 0; f < p.D.cols(); ++f) {
    for (Eigen::Index k = 0; k < 53; ++k) w[k] = std::clamp(w[k] + 0.05 * normal(rng), -0.1, 1.1);
    p.D.col(f) = p.B * w;
    for (Eigen::Index i = 0; i < 204; ++i) p.D(i, f) += 0.05 * normal(rng);
  }
  return p;
}

// The ICT capture problem (bench/ict_capture.hpp); empty B when the shared data is absent.
Problem ict_problem() {
  fg::bench::IctCaptureProblem ict = fg::bench::ict_capture_problem();
  return {ict.name, std::move(ict.B), std::move(ict.D), ict.l2};
}

const std::vector<Problem>& problems() {
  static const std::vector<Problem> all = [] {
    std::vector<Problem> v{random_problem()};
    Problem ict = ict_problem();
    if (ict.B.size()) v.push_back(std::move(ict));
    return v;
  }();
  return all;
}

fg::BoundedLsqSolver make_solver(const Problem& p) {
  fg::BoundedLsqOptions options;
  options.l2 = p.l2;
  return fg::BoundedLsqSolver(p.B, options);
}

// Per frame, warm-started from the previous frame (a sequence, as in the batch's chunks).
void BM_SolveWarm(benchmark::State& state) {
  const Problem& p = problems()[static_cast<size_t>(state.range(0))];
  const fg::BoundedLsqSolver solver = make_solver(p);
  fg::BoundedLsqState warm;
  Eigen::Index f = 0;
  long iterations = 0;
  VectorXd d;
  for (auto _ : state) {
    d = p.D.col(f);
    const fg::BoundedLsqResult r = solver.solve(d, warm);
    iterations += r.iterations;
    benchmark::DoNotOptimize(r.w.data());
    f = (f + 1) % p.D.cols();
  }
  state.SetLabel(p.name);
  state.counters["active_set_changes"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}

// Per frame from scratch (all weights at their lower bound).
void BM_SolveCold(benchmark::State& state) {
  const Problem& p = problems()[static_cast<size_t>(state.range(0))];
  const fg::BoundedLsqSolver solver = make_solver(p);
  Eigen::Index f = 0;
  long iterations = 0;
  VectorXd d;
  for (auto _ : state) {
    d = p.D.col(f);
    const fg::BoundedLsqResult r = solver.solve(d);
    iterations += r.iterations;
    benchmark::DoNotOptimize(r.w.data());
    f = (f + 1) % p.D.cols();
  }
  state.SetLabel(p.name);
  state.counters["active_set_changes"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}

// 10⁵ frames (the problem's frames repeated) through the parallel batch entry point.
void BM_Batch100k(benchmark::State& state) {
  const Problem& p = problems()[static_cast<size_t>(state.range(0))];
  const int threads = static_cast<int>(state.range(1));
  const fg::BoundedLsqSolver solver = make_solver(p);
  const Eigen::Index F = 100000;
  MatrixXd D(p.D.rows(), F);
  for (Eigen::Index f = 0; f < F; ++f) D.col(f) = p.D.col(f % p.D.cols());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<size_t>(threads));
  int unconverged = 0;
  for (auto _ : state) {
    const fg::BoundedLsqBatchResult r = fg::solve_bounded_lsq_batch(solver, D);
    unconverged = r.unconverged_frames;
    benchmark::DoNotOptimize(r.W.data());
  }
  state.SetLabel(p.name + " threads=" + std::to_string(threads));
  state.counters["unconverged"] = unconverged;
  // Seconds per frame (printed with an SI prefix: "7.1u" is 7.1 µs).
  state.counters["per_frame"] =
      benchmark::Counter(static_cast<double>(F), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

void register_all() {
  for (size_t i = 0; i < problems().size(); ++i) {
    const auto index = static_cast<int64_t>(i);
    benchmark::RegisterBenchmark(("SolveWarm/" + problems()[i].name).c_str(), BM_SolveWarm)
        ->Arg(index)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("SolveCold/" + problems()[i].name).c_str(), BM_SolveCold)
        ->Arg(index)
        ->Unit(benchmark::kMicrosecond);
    for (int threads : {1, 2}) {
      benchmark::RegisterBenchmark(("Batch100k/" + problems()[i].name).c_str(), BM_Batch100k)
          ->Args({index, threads})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->Iterations(3);
    }
  }
}

void write_doubles(const std::filesystem::path& path, const MatrixXd& M) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(M.data()),
            static_cast<std::streamsize>(sizeof(double) * static_cast<size_t>(M.size())));
}

// Problems for the SciPy peer: NAME.json (sizes, λ, bounds), NAME_B.bin, NAME_D.bin and
// NAME_W.bin (fg's batch solution, #K×#F), column-major little-endian doubles.
void export_problems(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  nlohmann::json index = nlohmann::json::array();
  for (const Problem& p : problems()) {
    const fg::BoundedLsqSolver solver = make_solver(p);
    const fg::BoundedLsqBatchResult r = fg::solve_bounded_lsq_batch(solver, p.D);
    write_doubles(folder / (p.name + "_B.bin"), p.B);
    write_doubles(folder / (p.name + "_D.bin"), p.D);
    write_doubles(folder / (p.name + "_W.bin"), MatrixXd(r.W.transpose()));
    index.push_back({{"name", p.name},
                     {"rows", p.B.rows()},
                     {"cols", p.B.cols()},
                     {"frames", p.D.cols()},
                     {"l2", p.l2},
                     {"lower", 0.0},
                     {"upper", 1.0}});
  }
  std::ofstream(folder / "problems.json") << index.dump(1) << "\n";
  std::cerr << "exported " << problems().size() << " problems to " << folder << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--export=", 9) == 0) {
      export_problems(argv[i] + 9);
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  register_all();
  benchmark::Initialize(&count, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
