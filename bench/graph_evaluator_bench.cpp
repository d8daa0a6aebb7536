// The dataflow engine's own overheads, on trivial numeric nodes
// (tests/support/graph_test_nodes.hpp): what a cache hit, a dirty mark and a compute cost per node,
// for a long chain and a wide fan.
#include <benchmark/benchmark.h>

#include "graph/evaluator.hpp"
#include "graph/registry.hpp"
#include "tests/support/graph_test_nodes.hpp"

namespace {

using namespace fg::graph;

std::unique_ptr<Executor> executor_for(int kind) {
  switch (kind) {
    case 1:
      return make_tbb_executor(2);
    case 2:
      return make_thread_pool_executor(2);
    default:
      return make_serial_executor();
  }
}
const char* executor_name(int kind) {
  return kind == 1 ? "tbb" : kind == 2 ? "threads" : "serial";
}

// Const -> Clamp(max) -> Scale x n: the last Scale is the tail.
struct Chain {
  explicit Chain(int n, int executor_kind = 0)
      : graph(registry), executor(executor_for(executor_kind)), eval(graph, cache, *executor) {
    testing::register_test_nodes(registry);
    head = graph.add_node("Const", "C");
    clamp = graph.add_node("Clamp", "M");
    graph.connect({head, "out"}, {clamp, "in"});
    NodeId prev = clamp;
    for (int i = 0; i < n; ++i) {
      const NodeId s = graph.add_node("Scale");
      graph.connect({prev, "out"}, {s, "in"});
      prev = s;
    }
    tail = Plug{prev, "out"};
  }
  void evaluate() {
    const EvalResult r = eval.evaluate(tail);
    if (!r.ok()) throw std::runtime_error(r.error);
  }
  Registry registry;
  Cache cache;
  Graph graph;
  std::unique_ptr<Executor> executor;
  Evaluator eval;
  NodeId head, clamp;
  Plug tail;
};

void per_node(benchmark::State& state, std::int64_t nodes) {
  state.counters["per_node"] =
      benchmark::Counter(static_cast<double>(nodes), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

// Every node is re-keyed from its inputs' hashes and found in the cache: the Clamp's output does
// not change when its max moves between 200 and 300, so only the Clamp computes.
void BM_CacheHitPerNode(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Chain chain(n);
  chain.evaluate();
  double max = 200;
  for (auto _ : state) {
    max = max == 200 ? 300 : 200;
    chain.graph.set_param(chain.clamp, "max", max);
    chain.evaluate();
  }
  // The Clamp's two keys (max 200 and 300) are cached after two rounds; nothing else computes.
  if (chain.eval.counters().computed > static_cast<std::uint64_t>(n + 4))
    state.SkipWithError("unexpected computes");
  per_node(state, n + 2);
}
BENCHMARK(BM_CacheHitPerNode)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

// A clean graph: asking again is one cache lookup, whatever the depth.
void BM_CleanPull(benchmark::State& state) {
  Chain chain(static_cast<int>(state.range(0)));
  chain.evaluate();
  for (auto _ : state) chain.evaluate();
}
BENCHMARK(BM_CleanPull)->Arg(10000);

// Marking n downstream nodes dirty (the evaluation that cleans them again is not timed).
void BM_DirtyPropagationPerNode(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Chain chain(n);
  double value = 0;
  for (auto _ : state) {
    state.PauseTiming();
    chain.evaluate();
    state.ResumeTiming();
    chain.graph.set_param(chain.head, "value", ++value);
  }
  per_node(state, n + 2);
}
BENCHMARK(BM_DirtyPropagationPerNode)->Arg(10000)->Unit(benchmark::kMicrosecond);

// A new head value: all 10,000 Scale nodes compute (overhead of a compute, not of a hit).
void BM_Chain10kFullRecompute(benchmark::State& state) {
  Chain chain(10000, static_cast<int>(state.range(0)));
  double value = 0;
  for (auto _ : state) {
    chain.graph.set_param(chain.head, "value", ++value);
    chain.evaluate();
  }
  state.SetLabel(executor_name(static_cast<int>(state.range(0))));
  per_node(state, 10002);
}
BENCHMARK(BM_Chain10kFullRecompute)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// One Const fanned out to `width` Blob-sized Scale branches, all requested at once.
void BM_WideGraph(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int kind = static_cast<int>(state.range(1));
  Registry registry;
  testing::register_test_nodes(registry);
  Graph graph(registry);
  Cache cache;
  const auto executor = executor_for(kind);
  Evaluator eval(graph, cache, *executor);
  const NodeId head = graph.add_node("Const");
  std::vector<Plug> outs;
  for (int i = 0; i < width; ++i) {
    const NodeId s = graph.add_node("Scale");
    graph.set_param(s, "factor", double(i % 997));
    graph.connect({head, "out"}, {s, "in"});
    outs.push_back({s, "out"});
  }
  double value = 0;
  for (auto _ : state) {
    graph.set_param(head, "value", ++value);
    for (const EvalResult& r : eval.evaluate(outs))
      if (!r.ok()) state.SkipWithError(r.error.c_str());
  }
  state.SetLabel(executor_name(kind));
  per_node(state, width + 1);
}
BENCHMARK(BM_WideGraph)
    ->ArgsProduct({{1000, 10000}, {0, 1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
