#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "graph/builtin_nodes.hpp"
#include "graph/evaluator.hpp"
#include "graph/preset.hpp"
#include "graph/registry.hpp"
#include "tests/support/graph_test_nodes.hpp"

namespace fg::graph {
namespace {

using testing::compute_log;
using ::testing::HasSubstr;

// Inner graph: x (Input) -> Scale(gain) -> y (Output); "gain" exposed.
std::unique_ptr<Graph> scale_subgraph(const Registry& registry, double gain) {
  auto inner = std::make_unique<Graph>(registry);
  const NodeId x = inner->add_node(kInputType, "x");
  inner->set_param(x, "type", std::string("Double"));
  const NodeId s = inner->add_node("Scale", "S");
  const NodeId y = inner->add_node(kOutputType, "y");
  inner->set_param(y, "type", std::string("Double"));
  inner->connect({x, "value"}, {s, "in"});
  inner->connect({s, "out"}, {y, "value"});
  inner->set_param(s, "factor", gain);
  inner->expose("gain", s, "factor");
  return inner;
}

class GraphSubgraphTest : public ::testing::Test {
 protected:
  GraphSubgraphTest() : graph(registry), evaluator(graph, cache, *executor) {
    testing::register_test_nodes(registry);
    compute_log().clear();
  }
  NodeId add_group(const std::string& name, double gain) {
    auto group = std::make_unique<GroupNode>(scale_subgraph(registry, gain));
    registry.adopt(*group, kGroupType);
    return graph.add_node(std::move(group), name);
  }
  double value(const std::string& plug) {
    const EvalResult r = evaluator.evaluate(graph.plug(plug));
    EXPECT_TRUE(r.ok()) << r.error;
    return r.value ? *value_if<double>(*r.value) : -1;
  }

  Registry registry;
  Cache cache;
  std::unique_ptr<Executor> executor = make_thread_pool_executor(2);
  Graph graph;
  Evaluator evaluator;
};

TEST_F(GraphSubgraphTest, GroupPromotesInputsOutputsAndParameters) {
  const NodeId g = add_group("G", 3.0);
  const auto node = graph.node(g);
  ASSERT_EQ(node->inputs().size(), 1u);
  EXPECT_EQ(node->inputs()[0].name, "x");
  EXPECT_EQ(node->inputs()[0].type, "Double");
  ASSERT_EQ(node->outputs().size(), 1u);
  EXPECT_EQ(node->outputs()[0].name, "y");
  EXPECT_EQ(graph.param(g, "gain"), ParamValue(3.0));

  graph.set_param(graph.add_node("Const", "C"), "value", 2.0);
  graph.connect(graph.plug("C.out"), graph.plug("G.x"));
  EXPECT_EQ(value("G.y"), 6.0);
  compute_log().clear();
  EXPECT_EQ(value("G.y"), 6.0);
  EXPECT_EQ(compute_log().total(), 0);
  graph.set_param(g, "gain", 5.0);
  EXPECT_EQ(value("G.y"), 10.0);
  EXPECT_EQ(compute_log().names(), std::vector<std::string>{"S"});
}

TEST_F(GraphSubgraphTest, GroupErrorsNameTheInnerNode) {
  add_group("G", 1.0);
  const EvalResult r = evaluator.evaluate(graph.plug("G.y"));
  EXPECT_EQ(r.error,
            "G.y: inside the group: y.value: upstream failed: x (x.value: no value was set on "
            "this input)");
}

TEST_F(GraphSubgraphTest, GroupRoundTripsThroughAPreset) {
  const NodeId g = add_group("G", 3.0);
  graph.set_param(g, "gain", 4.0);
  graph.set_param(graph.add_node("Const", "C"), "value", 2.0);
  graph.connect(graph.plug("C.out"), graph.plug("G.x"));
  EXPECT_EQ(value("G.y"), 8.0);  // the compute sets inner values: saving must not see them
  const std::string text = save_preset(graph);
  EXPECT_THAT(text, HasSubstr("\"graph\": {"));
  const auto loaded = load_preset(registry, text);
  EXPECT_EQ(save_preset(*loaded), text);
  Evaluator other(*loaded, cache, *executor);
  EXPECT_EQ(*value_if<double>(*other.evaluate(loaded->plug("G.y")).value), 8.0);
}

TEST_F(GraphSubgraphTest, ReferenceNodeLoadsAPresetFileAsOneNode) {
  const std::string dir = ::testing::TempDir();
  {
    Graph sub(registry);
    sub.add_node(kInputType, "x");
    sub.add_node("Scale", "S");
    sub.add_node(kOutputType, "y");
    sub.connect(sub.plug("x.value"), sub.plug("S.in"));
    sub.connect(sub.plug("S.out"), sub.plug("y.value"));
    sub.set_param(sub.id("S"), "factor", 10.0);
    sub.expose("gain", sub.id("S"), "factor");
    save_preset_file(sub, dir + "/graph_sub_ref.json");
  }
  std::ofstream(dir + "/graph_uses_ref.json") << R"({"format_version": 1, "nodes": [
      {"name": "C", "type": "Const", "type_version": 1, "params": {"value": 1.5}},
      {"name": "R", "type": "Reference", "type_version": 1, "reference": "graph_sub_ref.json",
       "params": {"gain": 2.0}}],
      "wires": [{"from": "C.out", "to": "R.x"}]})";
  const auto g = load_preset_file(registry, dir + "/graph_uses_ref.json");
  Evaluator ev(*g, cache, *executor);
  const EvalResult r = ev.evaluate(g->plug("R.y"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*value_if<double>(*r.value), 3.0);
  const std::string saved = save_preset(*g);
  EXPECT_THAT(saved, HasSubstr("\"reference\": \"graph_sub_ref.json\""));
  EXPECT_THAT(saved, ::testing::Not(HasSubstr("\"graph\"")));
}

TEST_F(GraphSubgraphTest, ReferenceCycleIsRefused) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/graph_cycle_a.json")
      << R"({"format_version": 1, "nodes": [{"name": "B", "type": "Reference",
             "type_version": 1, "reference": "graph_cycle_b.json"}]})";
  std::ofstream(dir + "/graph_cycle_b.json")
      << R"({"format_version": 1, "nodes": [{"name": "A", "type": "Reference",
             "type_version": 1, "reference": "graph_cycle_a.json"}]})";
  try {
    load_preset_file(registry, dir + "/graph_cycle_a.json");
    FAIL() << "no error";
  } catch (const PresetError& e) {
    EXPECT_THAT(e.what(), HasSubstr("reference cycle"));
  }
}

// --- editing a group: a copy of its graph edited, a new group in its place ---

TEST_F(GraphSubgraphTest, EditGroupReplacesTheGroupAndRecomputesDownstream) {
  const NodeId g = add_group("G", 3.0);
  graph.set_param(graph.add_node("Const", "C"), "value", 2.0);
  graph.connect(graph.plug("C.out"), graph.plug("G.x"));
  const NodeId down = graph.add_node("Scale", "Down");
  graph.connect(graph.plug("G.y"), graph.plug("Down.in"));
  graph.set_position(g, 10, 20);
  EXPECT_EQ(value("Down.out"), 6.0);
  const auto before = graph.node(g);
  const Graph& old_inner = dynamic_cast<const GroupNode&>(*before).inner();
  const NodeId s = old_inner.id("S");

  compute_log().clear();
  edit_group(graph, g, [&](Graph& inner) {
    EXPECT_NE(&inner, &old_inner);  // a copy, same ids
    EXPECT_EQ(inner.id("S"), s);
    EXPECT_EQ(inner.state(s), NodeState::Clean);  // the memo comes along
    inner.set_param(s, "factor", 4.0);
  });
  EXPECT_NE(graph.node(g), before);
  EXPECT_EQ(dynamic_cast<const GroupNode&>(*before).inner().param(s, "factor"), ParamValue(3.0));
  EXPECT_EQ(graph.param(g, "gain"), ParamValue(4.0));  // the edited value is the group's now
  EXPECT_EQ(graph.state(g), NodeState::Dirty);
  EXPECT_EQ(graph.state(down), NodeState::Dirty);
  EXPECT_EQ(graph.name(g), "G");
  EXPECT_EQ(graph.position(g), (std::array{10.0, 20.0}));
  EXPECT_EQ(graph.wires().size(), 2u);  // both wires kept
  EXPECT_EQ(value("Down.out"), 8.0);
  EXPECT_EQ(compute_log().names(), (std::vector<std::string>{"S", "Down"}));
}

TEST_F(GraphSubgraphTest, EditGroupStartsFromTheGroupsParameterValues) {
  const NodeId g = add_group("G", 3.0);
  graph.set_param(graph.add_node("Const", "C"), "value", 2.0);
  graph.connect(graph.plug("C.out"), graph.plug("G.x"));
  graph.set_param(g, "gain", 5.0);  // not yet in the inner graph: no evaluation since
  edit_group(graph, g, [](Graph& inner) {
    EXPECT_EQ(inner.param(inner.id("S"), "factor"), ParamValue(5.0));
    inner.set_position(inner.id("S"), 1, 2);
  });
  EXPECT_EQ(graph.param(g, "gain"), ParamValue(5.0));
  EXPECT_EQ(value("G.y"), 10.0);
}

TEST_F(GraphSubgraphTest, EditGroupThatChangesNoValueDirtiesNothing) {
  const NodeId g = add_group("G", 3.0);
  graph.set_param(graph.add_node("Const", "C"), "value", 2.0);
  graph.connect(graph.plug("C.out"), graph.plug("G.x"));
  EXPECT_EQ(value("G.y"), 6.0);
  edit_group(graph, g, [](Graph& inner) { inner.set_position(inner.id("S"), 100, 0); });
  EXPECT_EQ(graph.state(g), NodeState::Clean);
  compute_log().clear();
  EXPECT_EQ(value("G.y"), 6.0);
  EXPECT_EQ(compute_log().total(), 0);
}

TEST_F(GraphSubgraphTest, EditGroupChangesItsPortsAndKeepsTheWiresThatFit) {
  const NodeId g = add_group("G", 3.0);
  graph.set_param(graph.add_node("Const", "C"), "value", 2.0);
  graph.connect(graph.plug("C.out"), graph.plug("G.x"));
  graph.connect(graph.plug("G.y"), graph.plug(graph.name(graph.add_node("Scale", "Down")) + ".in"));
  edit_group(graph, g, [](Graph& inner) {
    inner.set_param(inner.add_node(kInputType, "z"), "type", std::string("Double"));
    inner.rename_node(inner.id("y"), "result");
  });
  const auto node = graph.node(g);
  ASSERT_EQ(node->inputs().size(), 2u);
  EXPECT_EQ(node->inputs()[1].name, "z");
  EXPECT_EQ(node->outputs()[0].name, "result");
  ASSERT_EQ(graph.wires().size(), 1u);  // G.y is gone, and its wire with it
  EXPECT_EQ(graph.wires()[0].to, graph.plug("G.x"));
}

TEST_F(GraphSubgraphTest, EditGroupThatThrowsChangesNothing) {
  const NodeId g = add_group("G", 3.0);
  const auto before = graph.node(g);
  EXPECT_THROW(edit_group(graph, g,
                          [](Graph& inner) {
                            inner.set_param(inner.id("S"), "factor", 9.0);
                            inner.id("nothing");
                          }),
               EditError);
  EXPECT_EQ(graph.node(g), before);
  EXPECT_EQ(graph.param(g, "gain"), ParamValue(3.0));
}

TEST_F(GraphSubgraphTest, EditGroupRefusesAReferenceNamingItsFile) {
  const std::string dir = ::testing::TempDir();
  save_preset_file(*scale_subgraph(registry, 2.0), dir + "/graph_edit_ref.json");
  const NodeId r = graph.add_node(make_reference_node(registry, "graph_edit_ref.json", dir), "Rig");
  try {
    edit_group(graph, r, [](Graph&) {});
    FAIL() << "no error";
  } catch (const EditError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'Rig' is a Reference to 'graph_edit_ref.json'"));
  }
  EXPECT_THROW(edit_group(graph, graph.add_node("Const", "C"), [](Graph&) {}), EditError);
}

TEST_F(GraphSubgraphTest, CloneKeepsIdsWiresExposuresAndFolders) {
  auto inner = scale_subgraph(registry, 2.0);
  inner->set_base_dir("/presets");
  inner->set_output_dir("/renders");
  inner->set_position(inner->id("S"), 3, 4);
  const auto copy = inner->clone();
  EXPECT_EQ(copy->nodes(), inner->nodes());
  EXPECT_EQ(copy->wires(), inner->wires());
  EXPECT_EQ(copy->structure_hash(), inner->structure_hash());
  EXPECT_EQ(copy->exposed_value("gain"), ParamValue(2.0));
  EXPECT_EQ(copy->base_dir(), "/presets");
  EXPECT_EQ(copy->output_dir(), "/renders");
  EXPECT_EQ(copy->position(copy->id("S")), (std::array{3.0, 4.0}));
  copy->set_param(copy->id("S"), "factor", 7.0);  // the copy alone
  EXPECT_EQ(inner->param(inner->id("S"), "factor"), ParamValue(2.0));
  EXPECT_EQ(copy->add_node("Scale"), inner->add_node("Scale"));  // numbered on from the same id
}

}  // namespace
}  // namespace fg::graph
