// PCA expression-space comparison at the paper's sizes: 33 target shapes, a region of 37 markers
// (111 coordinates; the ICT lower face), 180 or 10⁵ source frames.
//   bench_expression_space
#include <benchmark/benchmark.h>

#include <random>

#include "core/expression_space.hpp"

namespace {

Eigen::MatrixXd gaussian(int rows, int cols, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd X(rows, cols);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = normal(random);
  return X;
}

void BM_CompareExpressionSpace(benchmark::State& state) {
  const int shapes = 33, coordinates = 111, frames = static_cast<int>(state.range(0));
  const Eigen::MatrixXd target = gaussian(shapes, coordinates, 1);
  // Frames mix the shapes with weights beyond [0, 1] so some leave the target range.
  const Eigen::MatrixXd source = 0.6 * gaussian(frames, shapes, 2) * target;
  std::size_t flagged = 0;
  for (auto _ : state) {
    const fg::RegionExpressionSpace space = fg::compare_expression_space(target, source);
    flagged = space.problematic.size();
    benchmark::DoNotOptimize(flagged);
  }
  state.counters["flagged"] = static_cast<double>(flagged);
  state.counters["frames"] = frames;
}

BENCHMARK(BM_CompareExpressionSpace)->Arg(180)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
