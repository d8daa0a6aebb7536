// Parallel branches, cancellation and concurrent edits. Everything here runs on the std::thread
// executor; the TBB variants are skipped under ThreadSanitizer (TBB is not instrumented).
#include <gtest/gtest.h>

#include <thread>

#include "graph/evaluator.hpp"
#include "graph/registry.hpp"
#include "tests/support/graph_test_nodes.hpp"

#if defined(__SANITIZE_THREAD__)
constexpr bool kUnderThreadSanitizer = true;
#else
constexpr bool kUnderThreadSanitizer = false;
#endif

namespace fg::graph {
namespace {

using testing::compute_log;
using testing::slow_gate;

class GraphThreadsTest : public ::testing::TestWithParam<std::string> {
 protected:
  GraphThreadsTest()
      : executor(GetParam() == "tbb" ? make_tbb_executor(2) : make_thread_pool_executor(2)),
        graph(registry),
        evaluator(graph, cache, *executor) {
    testing::register_test_nodes(registry);
    compute_log().clear();
    slow_gate().reset();
    std::lock_guard lock(testing::slow_intervals_mutex());
    testing::slow_intervals().clear();
  }
  void SetUp() override {
    if (GetParam() == "tbb" && kUnderThreadSanitizer) GTEST_SKIP() << "TBB is not instrumented";
  }
  void wire(const std::string& from, const std::string& to) {
    graph.connect(graph.plug(from), graph.plug(to));
  }
  double value_of(const EvalResult& r) {
    EXPECT_TRUE(r.ok()) << r.error;
    return r.value ? *value_if<double>(*r.value) : -1;
  }
  // C(1) -> W (Slow, waits at the gate until opened or cancelled) -> S (Scale x2)
  void build_slow_chain() {
    graph.set_param(graph.add_node("Const", "C"), "value", 1.0);
    graph.add_node("Slow", "W");
    graph.set_param(graph.add_node("Scale", "S"), "factor", 2.0);
    wire("C.out", "W.in");
    wire("W.out", "S.in");
  }

  Registry registry;
  Cache cache;
  std::unique_ptr<Executor> executor;
  Graph graph;
  Evaluator evaluator;
};

TEST_P(GraphThreadsTest, TwoSlowBranchesOverlap) {
  // Each Slow node waits (up to 3 s) until both are inside: run serially, the first times out
  // before the second starts and the intervals do not overlap.
  graph.set_param(graph.add_node("Const", "C"), "value", 1.0);
  for (const char* n : {"L", "R"}) graph.set_param(graph.add_node("Slow", n), "quorum", 2);
  graph.add_node("Add", "A");
  wire("C.out", "L.in");
  wire("C.out", "R.in");
  wire("L.out", "A.a");
  wire("R.out", "A.b");
  EXPECT_EQ(value_of(evaluator.evaluate(graph.plug("A.out"))), 4.0);
  std::lock_guard lock(testing::slow_intervals_mutex());
  const auto& iv = testing::slow_intervals();
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_LT(std::max(iv[0].start, iv[1].start), std::min(iv[0].end, iv[1].end))
      << "branches ran one after the other";
}

TEST_P(GraphThreadsTest, CancellingMidEvaluationLeavesTheCacheConsistent) {
  build_slow_chain();
  EvalResult first;
  std::thread worker([&] { first = evaluator.evaluate(graph.plug("S.out")); });
  ASSERT_TRUE(slow_gate().wait_inside(1, std::chrono::seconds(10)));
  EXPECT_EQ(graph.state(graph.id("W")), NodeState::Computing);  // what the editor's badge reads
  evaluator.cancel();
  worker.join();
  EXPECT_TRUE(first.cancelled);
  EXPECT_EQ(graph.state(graph.id("C")), NodeState::Clean);
  EXPECT_EQ(graph.state(graph.id("W")), NodeState::Dirty);
  EXPECT_EQ(graph.state(graph.id("S")), NodeState::Dirty);
  EXPECT_EQ(compute_log().names(), (std::vector<std::string>{"C", "W"}));

  slow_gate().open();
  EXPECT_EQ(value_of(evaluator.evaluate(graph.plug("S.out"))), 4.0);
  EXPECT_EQ(compute_log().names(), (std::vector<std::string>{"C", "W", "W", "S"}));
}

TEST_P(GraphThreadsTest, AnEditCancelsRunningWorkFirst) {
  build_slow_chain();
  EvalResult first;
  std::thread worker([&] { first = evaluator.evaluate(graph.plug("S.out")); });
  ASSERT_TRUE(slow_gate().wait_inside(1, std::chrono::seconds(10)));
  graph.set_param(graph.id("S"), "factor", 3.0);  // from this ("UI") thread
  worker.join();
  EXPECT_TRUE(first.cancelled);
  slow_gate().open();
  EXPECT_EQ(value_of(evaluator.evaluate(graph.plug("S.out"))), 6.0);
  EXPECT_EQ(compute_log().count("C"), 1);
}

class ProgressObserver : public GraphObserver {
 public:
  void node_progress(NodeId, double f) override { last = f; }
  std::atomic<double> last{-1};
};

TEST_P(GraphThreadsTest, ProgressReachesObservers) {
  build_slow_chain();
  ProgressObserver observer;
  graph.add_observer(&observer);
  slow_gate().open();
  value_of(evaluator.evaluate(graph.plug("S.out")));
  graph.remove_observer(&observer);
  EXPECT_EQ(observer.last.load(), 0.5);
}

// "S3"; built with += because GCC 12 warns falsely (-Wrestrict) on "S" + std::to_string(i).
std::string stage(int i) {
  std::string name = "S";
  name += std::to_string(i);
  return name;
}

TEST_P(GraphThreadsTest, ConcurrentEditAndEvaluateAgree) {
  // A worker evaluates in a loop while this thread edits; afterwards the graph must give the
  // value of its final state. ThreadSanitizer checks the interleavings in the TSan build.
  slow_gate().open();
  graph.set_param(graph.add_node("Const", "C"), "value", 1.0);
  std::string prev = "C";
  for (int i = 0; i < 8; ++i) {
    const std::string n = stage(i);
    graph.add_node("Scale", n);
    wire(prev + ".out", n + ".in");
    prev = n;
  }
  graph.add_node("Slow", "W");
  wire(prev + ".out", "W.in");
  std::atomic<bool> stop{false};
  std::atomic<int> finished{0};
  std::thread worker([&] {
    while (!stop) {
      const EvalResult r = evaluator.evaluate(graph.plug("W.out"));
      // The rewire below is two edits: an evaluation that starts between them sees W.in unwired,
      // and that error is the right answer for that state (seen under ASan, where runs are slow).
      const bool between_rewire_edits =
          r.error.find("W.in: input is not connected") != std::string::npos;
      EXPECT_TRUE(r.ok() || r.cancelled || between_rewire_edits) << r.error;
      ++finished;
    }
  });
  // At least 200 edits, and go on until the worker has finished a few evaluations.
  for (int i = 0; i < 200 || (finished < 20 && i < 1000000); ++i) {
    graph.set_param(graph.id(stage(i % 8)), "factor", 1.0 + (i % 3));
    if (i % 50 == 0) {
      graph.disconnect(graph.plug("W.in"));
      wire("S7.out", "W.in");
    }
    std::this_thread::yield();
  }
  stop = true;
  worker.join();
  EXPECT_GT(finished.load(), 0);
  double expected = 1.0;
  for (int k = 0; k < 8; ++k)
    expected *= std::get<double>(graph.param(graph.id("S" + std::to_string(k)), "factor"));
  EXPECT_EQ(value_of(evaluator.evaluate(graph.plug("W.out"))), expected + 1);
}

INSTANTIATE_TEST_SUITE_P(Executors, GraphThreadsTest, ::testing::Values("threads", "tbb"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace fg::graph
