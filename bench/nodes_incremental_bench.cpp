// Full evaluation of the supplemental preset on the procedural sample (fresh cache) against the
// incremental re-evaluation after a Shell Sculpt edit (only Sculpt, FinalSolve and Report run).
// Counters: nodes computed per evaluation.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "core/io/atomic_file.hpp"
#include "graph/evaluator.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"
#include "samples/sample_case.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& case_root() {
  static const fs::path root = [] {
    const fs::path dir =
        fs::temp_directory_path() / ("facegraph-nodes-bench-" + std::to_string(::getpid()));
    fg::samples::SampleOptions o;
    o.frames = 100;
    fg::samples::write_sample_case(dir / "out" / "sample", fg::samples::make_sample_case(o));
    fs::create_directories(dir / "samples");
    return dir;
  }();
  return root;
}

const fg::graph::Registry& registry() {
  static const fg::graph::Registry* r = [] {
    auto* registry = new fg::graph::Registry();
    fg::nodes::register_face_nodes(*registry);
    return registry;
  }();
  return *r;
}

std::unique_ptr<fg::graph::Graph> load_graph() {
  const fs::path file = fs::path(FACEGRAPH_SOURCE_DIR) / "samples" / "supplemental_retarget.json";
  return fg::graph::load_preset(registry(), fg::read_file(file), file.string(),
                                (case_root() / "samples").string());
}

void check(const fg::graph::EvalResult& r, benchmark::State& state) {
  if (!r.ok()) state.SkipWithError(r.error.c_str());
}

void BM_FullEvaluation(benchmark::State& state) {
  const std::unique_ptr<fg::graph::Graph> g = load_graph();
  std::uint64_t computed = 0;
  for (auto _ : state) {
    fg::graph::Cache cache;
    fg::graph::Evaluator evaluator(*g, cache);
    check(evaluator.evaluate(g->plug("Report.report")), state);
    computed = evaluator.counters().computed;
  }
  state.counters["nodes_computed"] = static_cast<double>(computed);
}

void BM_IncrementalAfterSculptEdit(benchmark::State& state) {
  const std::unique_ptr<fg::graph::Graph> g = load_graph();
  fg::graph::Cache cache;
  fg::graph::Evaluator evaluator(*g, cache);
  check(evaluator.evaluate(g->plug("Report.report")), state);
  const fg::graph::NodeId sculpt = g->id("Sculpt");
  double kb = 1.0;
  std::uint64_t computed = 0;
  for (auto _ : state) {
    kb += 1e-3;  // a new value every time, so nothing is served from an earlier iteration
    g->set_param(sculpt, "shell_kb", kb);
    evaluator.reset_counters();
    check(evaluator.evaluate(g->plug("Report.report")), state);
    computed = evaluator.counters().computed;
  }
  state.counters["nodes_computed"] = static_cast<double>(computed);
}

BENCHMARK(BM_FullEvaluation)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IncrementalAfterSculptEdit)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(case_root(), ec);
  return 0;
}
