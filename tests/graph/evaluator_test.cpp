#include "graph/evaluator.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "graph/builtin_nodes.hpp"
#include "graph/registry.hpp"
#include "tests/support/graph_test_nodes.hpp"

namespace fg::graph {
namespace {

using testing::compute_log;

class GraphEvaluatorTest : public ::testing::Test {
 protected:
  GraphEvaluatorTest() : graph(registry), evaluator(graph, cache, *executor) {
    testing::register_test_nodes(registry);
    compute_log().clear();
  }

  NodeId add(const std::string& type, const std::string& name) {
    return graph.add_node(type, name);
  }
  void wire(const std::string& from, const std::string& to) {
    graph.connect(graph.plug(from), graph.plug(to));
  }
  double value(const std::string& plug) {
    EvalResult r = evaluator.evaluate(graph.plug(plug));
    EXPECT_TRUE(r.ok()) << r.error;
    const double* v = r.value ? value_if<double>(*r.value) : nullptr;
    return v ? *v : -12345;
  }

  // C = Const(2) -> S = Scale(x3) -> A = Add(S, K), K = Const(10)
  void build_small_graph() {
    graph.set_param(add("Const", "C"), "value", 2.0);
    graph.set_param(add("Scale", "S"), "factor", 3.0);
    graph.set_param(add("Const", "K"), "value", 10.0);
    add("Add", "A");
    wire("C.out", "S.in");
    wire("S.out", "A.a");
    wire("K.out", "A.b");
  }

  Registry registry;
  Cache cache;
  std::unique_ptr<Executor> executor = make_serial_executor();
  Graph graph;
  Evaluator evaluator;
};

// An executor whose tasks run the moment they are spawned, on the spawning thread (as a busy
// pool may run them before the spawner's next statement).
class CallerRunsExecutor final : public Executor {
  class Group final : public TaskGroup {
   public:
    void spawn(std::function<void()> task) override { task(); }
    void wait() override {}
  };

 public:
  std::unique_ptr<TaskGroup> make_group() override { return std::make_unique<Group>(); }
  std::string name() const override { return "caller-runs"; }
  int concurrency() const override { return 1; }
};

// A dependent released by its upstream's run is not also started by the evaluator's first round
// of ready tasks: each node runs once, and nothing downstream starts before its inputs exist.
TEST_F(GraphEvaluatorTest, TasksFinishingWhileReadyTasksAreStartedRunOnce) {
  build_small_graph();
  CallerRunsExecutor caller_runs;
  Evaluator eager(graph, cache, caller_runs);
  const std::vector<EvalResult> results = eager.evaluate(
      {graph.plug("C.out"), graph.plug("S.out"), graph.plug("K.out"), graph.plug("A.out")});
  for (const EvalResult& r : results) EXPECT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(compute_log().count("S"), 1);
  EXPECT_EQ(compute_log().count("A"), 1);
  EXPECT_EQ(compute_log().total(), 4);
}

TEST_F(GraphEvaluatorTest, EvaluatingTwiceComputesOnce) {
  build_small_graph();
  EXPECT_EQ(value("A.out"), 16.0);
  EXPECT_EQ(compute_log().total(), 4);
  EXPECT_EQ(value("A.out"), 16.0);
  EXPECT_EQ(compute_log().total(), 4);
}

TEST_F(GraphEvaluatorTest, PullComputesOnlyWhatTheOutputNeeds) {
  build_small_graph();
  EXPECT_EQ(value("S.out"), 6.0);
  EXPECT_EQ(compute_log().names(), (std::vector<std::string>{"C", "S"}));
}

TEST_F(GraphEvaluatorTest, ChangingOneParameterRecomputesThatNodeAndDownstreamOnly) {
  build_small_graph();
  value("A.out");
  compute_log().clear();
  graph.set_param(graph.id("S"), "factor", 4.0);
  EXPECT_EQ(graph.state(graph.id("C")), NodeState::Clean);
  EXPECT_EQ(graph.state(graph.id("K")), NodeState::Clean);
  EXPECT_EQ(graph.state(graph.id("S")), NodeState::Dirty);
  EXPECT_EQ(graph.state(graph.id("A")), NodeState::Dirty);
  EXPECT_EQ(value("A.out"), 18.0);
  EXPECT_EQ(compute_log().names(), (std::vector<std::string>{"S", "A"}));
}

TEST_F(GraphEvaluatorTest, SettingAnEqualParameterValueDirtiesNothing) {
  build_small_graph();
  value("A.out");
  graph.set_param(graph.id("S"), "factor", 3.0);
  EXPECT_EQ(graph.state(graph.id("S")), NodeState::Clean);
}

TEST_F(GraphEvaluatorTest, IdenticalUpstreamValueStopsPropagation) {
  // C(2) -> Clamp(max 100) -> S -> A: raising max keeps Clamp's output 2, so S and A hit.
  graph.set_param(add("Const", "C"), "value", 2.0);
  add("Clamp", "M");
  add("Scale", "S");
  add("Add", "A");
  wire("C.out", "M.in");
  wire("M.out", "S.in");
  wire("S.out", "A.a");
  EXPECT_EQ(value("A.out"), 2.0);
  compute_log().clear();
  graph.set_param(graph.id("M"), "max", 200.0);
  EXPECT_EQ(value("A.out"), 2.0);
  EXPECT_EQ(compute_log().names(), std::vector<std::string>{"M"});
  EXPECT_EQ(graph.state(graph.id("A")), NodeState::Clean);
}

TEST_F(GraphEvaluatorTest, ReconnectingAWireThatBringsTheSameValueRecomputesNothing) {
  build_small_graph();
  value("A.out");
  compute_log().clear();
  graph.disconnect(graph.plug("A.b"));
  graph.connect(graph.plug("K.out"), graph.plug("A.b"));
  EXPECT_EQ(value("A.out"), 16.0);
  EXPECT_EQ(compute_log().total(), 0);
}

TEST_F(GraphEvaluatorTest, DiamondComputesTheSharedUpstreamOnce) {
  graph.set_param(add("Const", "C"), "value", 1.0);
  graph.set_param(add("Scale", "L"), "factor", 2.0);
  graph.set_param(add("Scale", "R"), "factor", 3.0);
  add("Add", "A");
  wire("C.out", "L.in");
  wire("C.out", "R.in");
  wire("L.out", "A.a");
  wire("R.out", "A.b");
  EXPECT_EQ(value("A.out"), 5.0);
  EXPECT_EQ(compute_log().count("C"), 1);
  EXPECT_EQ(compute_log().total(), 4);
}

TEST_F(GraphEvaluatorTest, TwoNodesWithEqualKeysShareOneCacheEntry) {
  graph.set_param(add("Const", "C1"), "value", 5.0);
  graph.set_param(add("Const", "C2"), "value", 5.0);
  EXPECT_EQ(value("C1.out"), 5.0);
  EXPECT_EQ(value("C2.out"), 5.0);
  EXPECT_EQ(compute_log().names(), std::vector<std::string>{"C1"});
}

TEST_F(GraphEvaluatorTest, CacheLimitEvictsLeastRecentlyUsed) {
  // Three 8 kB blobs in a cache that holds two.
  for (const char* n : {"B1", "B2", "B3"}) graph.set_param(add("Blob", n), "value", double(n[1]));
  const std::size_t blob = make_value(std::vector<double>(1000))->byte_size();
  cache.set_limit(2 * blob + blob / 2);
  evaluator.evaluate(graph.plug("B1.out"));
  evaluator.evaluate(graph.plug("B2.out"));
  evaluator.evaluate(graph.plug("B1.out"));  // B1 is now the most recently used
  evaluator.evaluate(graph.plug("B3.out"));  // evicts B2
  EXPECT_EQ(cache.stats().evictions, 1u);
  EXPECT_EQ(cache.stats().entries, 2u);
  EXPECT_LE(cache.stats().bytes, cache.stats().limit);
  compute_log().clear();
  evaluator.evaluate(graph.plug("B1.out"));
  evaluator.evaluate(graph.plug("B3.out"));
  EXPECT_EQ(compute_log().total(), 0);
  evaluator.evaluate(graph.plug("B2.out"));
  EXPECT_EQ(compute_log().names(), std::vector<std::string>{"B2"});
}

TEST_F(GraphEvaluatorTest, EvictedUpstreamIsRecomputedOnlyWhenNeeded) {
  build_small_graph();
  value("A.out");
  cache.clear();
  compute_log().clear();
  EXPECT_EQ(value("A.out"), 16.0);
  EXPECT_EQ(compute_log().total(), 4);
}

TEST_F(GraphEvaluatorTest, FailedNodeNamesNodeAndPortAndDownstreamSaysUpstreamFailed) {
  graph.set_param(add("Const", "C"), "value", 1.0);
  add("Fail", "F");
  add("Scale", "S");
  wire("C.out", "F.in");
  wire("F.out", "S.in");
  EvalResult f = evaluator.evaluate(graph.plug("F.out"));
  EXPECT_EQ(f.error, "F.out: deliberate failure");
  EXPECT_EQ(f.failed_node, "F");
  EvalResult s = evaluator.evaluate(graph.plug("S.out"));
  EXPECT_EQ(s.error, "S.in: upstream failed: F");
  EXPECT_EQ(s.cause, "F.out: deliberate failure");
  EXPECT_EQ(graph.state(graph.id("F")), NodeState::Failed);
  EXPECT_EQ(graph.error(graph.id("S")), "S.in: upstream failed: F");
  // A failure is remembered until an edit: no second attempt.
  compute_log().clear();
  evaluator.evaluate(graph.plug("S.out"));
  EXPECT_EQ(compute_log().total(), 0);
  graph.set_param(graph.id("F"), "fail", false);
  EXPECT_EQ(value("S.out"), 1.0);
}

TEST_F(GraphEvaluatorTest, UnwiredRequiredInputIsAnErrorNamingThePort) {
  add("Scale", "S");
  EXPECT_EQ(evaluator.evaluate(graph.plug("S.out")).error, "S.in: input is not connected");
}

TEST_F(GraphEvaluatorTest, DisabledNodeForwardsItsPassThroughInput) {
  build_small_graph();
  EXPECT_EQ(value("A.out"), 16.0);
  compute_log().clear();
  graph.set_enabled(graph.id("S"), false);
  EXPECT_EQ(value("A.out"), 12.0);
  EXPECT_EQ(compute_log().names(), std::vector<std::string>{"A"});
  compute_log().clear();
  graph.set_enabled(graph.id("S"), true);
  EXPECT_EQ(value("A.out"), 16.0);  // both served from cache
  EXPECT_EQ(compute_log().total(), 0);
  EXPECT_THROW(graph.set_enabled(graph.id("C"), false), EditError);
}

TEST_F(GraphEvaluatorTest, InputNodeValueIsHashedByContent) {
  const NodeId in = add(kInputType, "In");
  add("Scale", "S");
  wire("In.value", "S.in");
  EXPECT_EQ(evaluator.evaluate(graph.plug("S.out")).cause,
            "In.value: no value was set on this input");
  graph.set_external_value(in, make_value(4.0));
  EXPECT_EQ(value("S.out"), 4.0);
  compute_log().clear();
  graph.set_external_value(in, make_value(4.0));  // another object, same content
  EXPECT_EQ(value("S.out"), 4.0);
  EXPECT_EQ(compute_log().total(), 0);
  graph.set_external_value(in, make_value(5.0));
  EXPECT_EQ(value("S.out"), 5.0);
  EXPECT_EQ(compute_log().names(), std::vector<std::string>{"S"});
  graph.set_param(in, "type", std::string("Int"));
  EXPECT_EQ(evaluator.evaluate(graph.plug("S.out")).error, "S.in: upstream failed: In");
}

TEST_F(GraphEvaluatorTest, NodeWithoutOutputsRunsOncePerInputContent) {
  class Sink : public Node {
   public:
    Sink() { add_input("in", "Double"); }
    void compute(ComputeContext& ctx) const override { compute_log().record(ctx.node_name()); }
  };
  registry.register_node<Sink>({"Sink", "Test", 1, ""});
  graph.set_param(add("Const", "C"), "value", 1.0);
  add("Sink", "Out");
  wire("C.out", "Out.in");
  EXPECT_TRUE(evaluator.evaluate(Plug{graph.id("Out"), ""}).ok());
  EXPECT_TRUE(evaluator.evaluate(Plug{graph.id("Out"), ""}).ok());
  EXPECT_EQ(compute_log().count("Out"), 1);
}

TEST_F(GraphEvaluatorTest, WrongOutputTypeIsReported) {
  class Liar : public Node {
   public:
    Liar() { add_output("out", "Double"); }
    void compute(ComputeContext& ctx) const override { ctx.output("out", std::string("x")); }
  };
  registry.register_node<Liar>({"Liar", "Test", 1, ""});
  add("Liar", "L");
  EXPECT_EQ(evaluator.evaluate(graph.plug("L.out")).error,
            "L.out: compute() produced String, declared Double");
}

TEST_F(GraphEvaluatorTest, CountersSeparateComputesFromHits) {
  build_small_graph();
  value("A.out");
  EXPECT_EQ(evaluator.counters().computed, 4u);
  graph.set_param(graph.id("K"), "value", 10.0);  // equal: no change
  value("A.out");
  EXPECT_EQ(evaluator.counters().computed, 4u);
  EXPECT_GE(evaluator.counters().cache_hits, 1u);
}

}  // namespace
}  // namespace fg::graph

namespace fg::graph {
namespace {

// Reads a number from a text file named by a tracked Path parameter.
class ReadNumber : public Node {
 public:
  ReadNumber() {
    add_output("out", "Double");
    add_param(ParamSpec::path("file", "").track_file());
  }
  void compute(ComputeContext& ctx) const override {
    testing::compute_log().record(ctx.node_name());
    std::ifstream in(ctx.param_as<std::string>("file"));
    double v = 0;
    if (!(in >> v)) throw PortError("file", "cannot read " + ctx.param_as<std::string>("file"));
    ctx.output("out", v);
  }
};

TEST_F(GraphEvaluatorTest, RefreshFilesRecomputesOnlyNodesWhoseFilesChanged) {
  registry.register_node<ReadNumber>({"ReadNumber", "Test", 1, ""});
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/graph_a.txt") << "1";
  std::ofstream(dir + "/graph_b.txt") << "2";
  graph.set_base_dir(dir);  // relative paths resolve here
  graph.set_param(add("ReadNumber", "RA"), "file", std::string("graph_a.txt"));
  graph.set_param(add("ReadNumber", "RB"), "file", std::string("graph_b.txt"));
  add("Add", "A");
  wire("RA.out", "A.a");
  wire("RB.out", "A.b");
  EXPECT_EQ(value("A.out"), 3.0);
  compute_log().clear();
  graph.refresh_files();  // nothing changed on disk
  EXPECT_EQ(value("A.out"), 3.0);
  EXPECT_EQ(compute_log().total(), 0);
  std::ofstream(dir + "/graph_b.txt") << "40";  // a different size: a different stamp
  graph.refresh_files();
  EXPECT_EQ(value("A.out"), 41.0);
  EXPECT_EQ(compute_log().names(), (std::vector<std::string>{"RB", "A"}));
}

}  // namespace
}  // namespace fg::graph

namespace fg::graph {
namespace {

// Lists what ComputeContext::upstream_cooks() says: "name:cooks" per upstream node.
class UpstreamList : public Node {
 public:
  UpstreamList() {
    add_input("in", "Any");
    add_output("out", "String");
  }
  void compute(ComputeContext& ctx) const override {
    std::string text;
    for (const NodeCook& c : ctx.upstream_cooks())
      text += (text.empty() ? "" : ",") + c.name + ":" + std::to_string(c.stats.cooks);
    ctx.output("out", text);
  }
};

// Names the file it would write: its writes_file parameter, as resolved.
class WriterNode : public Node {
 public:
  WriterNode() {
    add_output("out", "String");
    add_param(ParamSpec::text("path", "a.txt").writes_file());
  }
  void compute(ComputeContext& ctx) const override {
    compute_log().record(ctx.node_name());
    ctx.output("out", ctx.param_as<std::string>("path"));
  }
};

// An output parameter's relative value lies under the graph's output folder (never the base
// folder); changing that folder re-runs the writer; an absolute value or no folder keeps it.
TEST_F(GraphEvaluatorTest, OutputParametersResolveAgainstTheOutputFolder) {
  registry.register_node<WriterNode>({"Writer", "Test", 1, ""});
  const NodeId w = add("Writer", "W");
  graph.set_base_dir("/presets");
  const auto written = [&] {
    const EvalResult r = evaluator.evaluate(graph.plug("W.out"));
    EXPECT_TRUE(r.ok()) << r.error;
    return r.ok() ? *value_if<std::string>(*r.value) : std::string();
  };
  EXPECT_EQ(written(), "a.txt");
  graph.set_output_dir("/shots/out");
  EXPECT_EQ(graph.state(w), NodeState::Dirty);
  EXPECT_EQ(written(), "/shots/out/a.txt");
  graph.set_output_dir("/shots/renders");
  EXPECT_EQ(written(), "/shots/renders/a.txt");
  EXPECT_EQ(compute_log().count("W"), 3);
  graph.set_param(w, "path", std::string("/abs/b.txt"));
  EXPECT_EQ(written(), "/abs/b.txt");
}

// The evaluator records each compute(): its count, the bytes of its outputs and a wall time;
// a re-keyed node found in the cache says so and keeps its last cook; a bypassed one costs 0.
TEST_F(GraphEvaluatorTest, CookStatsAreRecordedAroundEachCompute) {
  build_small_graph();
  graph.set_param(add("Blob", "B"), "size", std::int64_t{100000});
  const NodeId s = graph.id("S"), b = graph.id("B");
  EXPECT_EQ(graph.cook_stats(s).cooks, 0u);
  value("A.out");
  ASSERT_TRUE(evaluator.evaluate(graph.plug("B.out")).ok());
  const CookStats blob = graph.cook_stats(b);
  EXPECT_EQ(blob.cooks, 1u);
  EXPECT_GE(blob.output_bytes, 100000 * sizeof(double));
  EXPECT_GT(blob.cook_ms, 0.0);
  EXPECT_FALSE(blob.cached);
  EXPECT_EQ(graph.cook_stats(s).cooks, 1u);
  EXPECT_EQ(graph.cook_stats(s).output_bytes, make_value(1.0)->byte_size());

  value("A.out");  // clean: nothing runs, nothing recorded
  EXPECT_EQ(graph.cook_stats(s).cooks, 1u);
  graph.set_param(s, "factor", 4.0);
  value("A.out");
  EXPECT_EQ(graph.cook_stats(s).cooks, 2u);
  graph.set_param(s, "factor", 3.0);  // back: found under its old key
  value("A.out");
  EXPECT_EQ(graph.cook_stats(s).cooks, 2u);
  EXPECT_TRUE(graph.cook_stats(s).cached);
  EXPECT_GE(graph.cook_stats(s).cook_ms, 0.0);

  graph.set_enabled(s, false);
  value("A.out");
  EXPECT_EQ(graph.cook_stats(s).cook_ms, 0.0);
  EXPECT_EQ(graph.cook_stats(s).output_bytes, 0u);
}

TEST_F(GraphEvaluatorTest, AFailedComputeRecordsItsTimeButNoOutputBytes) {
  graph.set_param(add("Const", "C"), "value", 1.0);
  add("Fail", "F");
  wire("C.out", "F.in");
  EXPECT_FALSE(evaluator.evaluate(graph.plug("F.out")).ok());
  EXPECT_EQ(graph.cook_stats(graph.id("F")).cooks, 1u);
  EXPECT_EQ(graph.cook_stats(graph.id("F")).output_bytes, 0u);
}

// A report writer sees every node upstream of it (not its siblings), in graph order, each
// already committed with this evaluation's cook.
TEST_F(GraphEvaluatorTest, UpstreamCooksListTheNodesThatFedThisOne) {
  registry.register_node<UpstreamList>({"UpstreamList", "Test", 1, ""});
  build_small_graph();
  graph.set_param(add("Const", "Other"), "value", 5.0);
  add("UpstreamList", "L");
  wire("A.out", "L.in");
  EvalResult r = evaluator.evaluate(graph.plug("L.out"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*value_if<std::string>(*r.value), "C:1,S:1,K:1,A:1");
}

}  // namespace
}  // namespace fg::graph
